"""Write the paper's cell from the authors' OpenRAVE files in data/paper_cell/ (robotsp.paper_cell reads
them; a test checks the committed files equal a fresh run): data/cells/airbus_vs060.yaml, and the VS060 as
the paper checked it, data/robots/denso_vs060_openrave/ (DENSO's URDF with the DAE's link meshes).

    .venv/bin/python tools/convert_paper_cell.py [--check]
"""

from __future__ import annotations

import argparse
import sys

import trimesh
import yaml

from robotsp.paper_cell import cell_mapping, dae_collision_meshes, openrave_urdf
from robotsp.paths import data_dir

HEADER = """\
# The paper's cell (Suárez-Ruiz, Lembono, Pham, ICRA 2018), converted from the authors' own OpenRAVE files
# in data/paper_cell/ (BSD-3, see its LICENSE and SOURCE.md) by tools/convert_paper_cell.py: do not edit by
# hand. The Denso VS060 as the paper checked it (denso_vs060_openrave: DENSO's URDF with the link meshes of
# the authors' COLLADA model) with that model's joint limits (J5 ±95°, J6 ±185°), the paper's home and
# joint velocity/acceleration limits; the Makita drill, its couplings and the Ensenso camera on the flange;
# the pedestal under the robot, the jig (its mesh, exact) and the panel with its fasteners. No floor: the
# paper's scene has none. Bodies collide only where they touch (contact_margin 0: OpenRAVE's checks counted
# penetration, not proximity). Metres and radians; world frame = the task file's frame.
"""
#: the VS060 as the paper's OpenRAVE model checks it
ROBOT_FOLDER = "robots/denso_vs060_openrave"
URDF_NAME = "vs060_openrave.urdf"


def render() -> dict:
    """Every file of the conversion: path relative to data/ -> text."""
    files = {"cells/airbus_vs060.yaml": HEADER + yaml.safe_dump(
        cell_mapping(), sort_keys=False, default_flow_style=None, width=110)}  # fmt: skip
    meshes = []
    for link, name, vertices, faces, pose in dae_collision_meshes():
        mesh = trimesh.Trimesh(vertices, faces, process=False)
        files[f"{ROBOT_FOLDER}/{name}.obj"] = trimesh.exchange.obj.export_obj(
            mesh, include_normals=False, include_color=False, include_texture=False, digits=17, header=None
        )
        meshes.append((link, f"{name}.obj", pose))
    files[f"{ROBOT_FOLDER}/{URDF_NAME}"] = openrave_urdf(meshes)
    return files


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--check", action="store_true", help="exit 1 if a committed file differs")
    args = ap.parse_args(argv)
    stale = []
    for name, text in render().items():
        path = data_dir() / name
        if args.check:
            if not path.is_file() or path.read_text(encoding="utf-8") != text:
                stale.append(name)
            continue
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_text(text, encoding="utf-8")
        print(f"wrote {path}")
    if args.check:
        print("up to date" if not stale else f"differ from a fresh conversion: {', '.join(stale)}")
    return 1 if stale else 0


if __name__ == "__main__":
    sys.exit(main())
