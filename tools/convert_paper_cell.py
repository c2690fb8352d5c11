"""Write data/cells/airbus_vs060.yaml, the paper's cell, from the authors' OpenRAVE files in
data/paper_cell/ (robotsp.paper_cell reads them; a test checks the committed file equals a fresh run).

    .venv/bin/python tools/convert_paper_cell.py [--check]
"""

from __future__ import annotations

import argparse
import sys

import yaml

from robotsp.paper_cell import cell_mapping
from robotsp.paths import data_dir

HEADER = """\
# The paper's cell (Suárez-Ruiz, Lembono, Pham, ICRA 2018), converted from the authors' own OpenRAVE files
# in data/paper_cell/ (BSD-3, see its LICENSE and SOURCE.md) by tools/convert_paper_cell.py: do not edit by
# hand. The Denso VS060 with the joint limits of its OpenRAVE model (J5 ±95°, J6 ±185°), the paper's home and
# joint velocity/acceleration limits; the Makita drill, its couplings and the Ensenso camera on the flange;
# the pedestal under the robot, the jig (its mesh, exact) and the panel with its fasteners. No floor: the
# paper's scene has none. Bodies collide only where they touch (contact_margin 0: OpenRAVE's checks counted
# penetration, not proximity). Metres and radians; world frame = the task file's frame.
"""


def render() -> str:
    return HEADER + yaml.safe_dump(cell_mapping(), sort_keys=False, default_flow_style=None, width=110)


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--check", action="store_true", help="exit 1 if the committed file differs")
    args = ap.parse_args(argv)
    path = data_dir() / "cells" / "airbus_vs060.yaml"
    text = render()
    if args.check:
        same = path.read_text(encoding="utf-8") == text
        print(f"{path}: {'up to date' if same else 'differs from a fresh conversion'}")
        return 0 if same else 1
    path.write_text(text, encoding="utf-8")
    print(f"wrote {path}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
