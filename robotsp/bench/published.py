"""A URDF as research cells publish it, for the benchmarks and tests: example-robot-data's UR5 copied into a
folder of its own (its joint-limited URDF) with mesh paths relative to the URDF, no SRDF, and a cell that
bolts it on a base plate (an ordinary obstacle, not named floor)."""

from __future__ import annotations

import re
import shutil
from pathlib import Path

from robotsp.paths import example_robot_data_share

UR = "example-robot-data/robots/ur_description"

CELL = """\
name: published_ur5
robot: {urdf: ur5/urdf/ur5.urdf, flange: tool0, home: [0, -1.9, 1.9, -1.57, -1.57, 0]}
tool: side_drill
obstacles:
  - {name: base_plate, box: [0.3, 0.3, 0.02], xyz: [0, 0, -0.01]}
  - {name: panel, box: [0.01, 0.55, 0.65], xyz: [0.575, 0, 0.445]}
standoff: 0.01
clearance: 0
"""


def published_ur5(folder: Path, *, package: str | None = None) -> Path:
    """Write ``folder/ur5/{urdf/ur5.urdf, meshes/*.stl}`` and ``folder/cell.yaml``; the cell's path.
    The URDF names its meshes ``../meshes/<file>`` or, with ``package``, ``package://<package>/meshes/<file>``
    (the folder ``ur5`` then holds a package.xml naming it)."""
    share = example_robot_data_share()
    root = folder / "ur5"
    (root / "urdf").mkdir(parents=True)
    (root / "meshes").mkdir()
    for stl in (share / UR / "meshes/ur5/collision").glob("*.stl"):
        shutil.copy(stl, root / "meshes" / stl.name)
    xml = (share / UR / "urdf/ur5_joint_limited_robot.urdf").read_text()
    prefix = "../meshes/" if package is None else f"package://{package}/meshes/"
    xml = re.sub(r"package://example-robot-data/robots/ur_description/meshes/ur5/(collision|visual)/"
                 r"(\w+)\.(stl|dae)", lambda m: f"{prefix}{m.group(2)}.stl", xml)  # fmt: skip
    (root / "urdf/ur5.urdf").write_text(xml)
    if package is not None:
        (root / "package.xml").write_text(f"<package format='3'><name>{package}</name></package>\n")
    cell = folder / "cell.yaml"
    cell.write_text(CELL)
    return cell
