"""Where robotsp's files are: the data shipped with the package and installed packages' share folders.

Nothing here assumes a source checkout: the data folder is the ``robotsp.data`` package (the
repository's ``data/`` in a checkout, bundled in a wheel)."""

from __future__ import annotations

import importlib.metadata
import importlib.resources
import os
from functools import cache
from pathlib import Path

from .errors import InputError, RobotspError


@cache
def data_dir() -> Path:
    """The folder of the data shipped with robotsp (Airbus panel, robot descriptions, cells)."""
    return Path(str(importlib.resources.files("robotsp.data")))


def airbus_panel_csv() -> Path:
    """The Airbus Shopfloor Challenge panel's task file."""
    return data_dir() / "airbus_panel.csv"


def cache_root() -> Path:
    """robotsp's cache folder (expanded xacro files, parsed meshes): ``$ROBOTSP_CACHE``, else
    ``$XDG_CACHE_HOME/robotsp`` (``~/.cache/robotsp``)."""
    root = os.environ.get("ROBOTSP_CACHE") or Path(os.environ.get("XDG_CACHE_HOME", "~/.cache")) / "robotsp"
    return Path(root).expanduser()


def write_atomically(out: Path, data: bytes) -> Path:
    """``data`` written to ``out`` (its folder made) through a temporary file beside it: a process reading
    ``out`` meanwhile sees the old file or the whole new one, never a part."""
    out.parent.mkdir(parents=True, exist_ok=True)
    tmp = out.with_name(f"{out.name}.tmp{os.getpid()}")
    tmp.write_bytes(data)
    tmp.replace(out)
    return out


@cache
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


def project_root(start=None) -> Path:
    """The artifact's root above ``start`` (default: the working directory): the nearest folder holding
    both ``notebooks/`` and ``data/``, so a notebook finds its result folders from JupyterLab or papermill."""
    here = Path.cwd() if start is None else Path(start)
    here = here.resolve()
    for folder in (here, *here.parents):
        if (folder / "notebooks").is_dir() and (folder / "data").is_dir():
            return folder
    raise InputError(f"no robotsp project (a folder with notebooks/ and data/) at or above {here}")


def project_path(path) -> Path:
    """``path`` as is when absolute, else under ``project_root()``."""
    p = Path(path)
    return p if p.is_absolute() else project_root() / p
