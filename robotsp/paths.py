"""Paths rooted at the repository (data, figures, results) and at installed packages' share folders."""
from __future__ import annotations

import importlib.metadata
from functools import lru_cache
from pathlib import Path

from .errors import RobotspError

PACKAGE_DIR = Path(__file__).resolve().parent
REPO_ROOT = PACKAGE_DIR.parent
DATA_DIR = REPO_ROOT / "data"
RESULTS_DIR = DATA_DIR / "results"
FIGURES_DIR = REPO_ROOT / "figures"
AIRBUS_PANEL_CSV = DATA_DIR / "airbus_panel.csv"


@lru_cache(maxsize=None)
def example_robot_data_share() -> Path:
    """The ``share`` folder of the installed example-robot-data wheel (its URDFs use package:// URIs
    relative to it); the wheel ships no Python loader, so it is found through the distribution's files."""
    try:
        dist = importlib.metadata.distribution("example-robot-data")
    except importlib.metadata.PackageNotFoundError:
        raise RobotspError("example-robot-data is not installed: pip install example-robot-data") from None
    for f in dist.files or ():
        parts = Path(f).parts
        if "example-robot-data" in parts and "share" in parts:
            share = Path(dist.locate_file(Path(*parts[: parts.index("share") + 1])))
            if (share / "example-robot-data" / "robots").is_dir():
                return share
    raise RobotspError("could not find example-robot-data's share folder in the installed wheel")
