"""``make bench``: the speed and quality figures of each stage and method, printed beside the paper's values
where it published them."""

from __future__ import annotations

import argparse
import importlib
import sys
import time

SECTIONS = (
    "pipeline",
    "cold",
    "layers",
    "robots",
    "metrics",
    "tsp",
    "step3",
    "methods",
    "plus",
    "scale",
    "cell",
    "check",
    "track",
)


def main(argv=None) -> int:
    p = argparse.ArgumentParser(prog="python -m robotsp.bench")
    p.add_argument("sections", nargs="*", default=list(SECTIONS), help=f"any of {', '.join(SECTIONS)}")
    args = p.parse_args(argv)
    for name in args.sections:
        if name not in SECTIONS:
            p.error(f"unknown section {name!r}; choose from {', '.join(SECTIONS)}")
        mod = importlib.import_module(f"robotsp.bench.{name}")
        print(f"== {name}: {mod.__doc__.strip().splitlines()[0]}", flush=True)
        t0 = time.perf_counter()
        for line in mod.run():
            print("  " + line, flush=True)
        print(f"  ({time.perf_counter() - t0:.1f} s wall)", flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
