"""The provenance of the committed results at the command line: print the record a result saved now would
carry, refuse a full `make figures` run from a tree that differs from its commit, and write README.md's
provenance block (between its markers) from the result tables' sidecars."""

from __future__ import annotations

import argparse
import json
import sys
from collections.abc import Sequence
from pathlib import Path

from robotsp import paths
from robotsp.errors import InputError
from robotsp.provenance import BEGIN, BLOCK, END, collect, git_state, read_sidecar, sidecar_path


def _readme() -> Path:
    return paths.project_path("README.md")


def _results() -> Path:
    return paths.project_path("data/results")


def results_block(results_dir: Path | str | None = None) -> str:
    """The README's provenance block for the result tables in ``results_dir``: one row per CSV (from its
    sidecar, or marked as having none), then the machines and package versions behind them."""
    results_dir = Path(_results() if results_dir is None else results_dir)
    rows, machines, packages = [], {}, {}
    for csv in sorted(results_dir.glob("*.csv")):
        side = sidecar_path(csv)
        if not side.is_file():
            rows.append(f"| `{csv.name}` | — | no record (made before provenance was recorded) | | | |")
            continue
        p = read_sidecar(side)
        commit = f"`{p.commit[:12]}`" if p.commit else "no git commit"
        tree = "—" if p.dirty is None else "dirty" if p.dirty else "clean"
        made = p.date.replace("T", " ").removesuffix("Z")[:16]
        wall = "—" if p.wall_time is None else f"{p.wall_time:.{1 if p.wall_time < 10 else 0}f} s"
        rows.append(f"| `{csv.name}` | {p.notebook or '—'} | {commit} | {tree} | {made} | {wall} |")
        machines.setdefault(p.machine, []).append(csv.stem)
        packages.setdefault(", ".join(f"{k} {v}" for k, v in p.packages.items()), []).append(csv.stem)
    lines = [BEGIN]
    if rows:
        lines += [
            "| results | notebook | commit | tree | made (UTC) | wall time |",
            "|---|---|---|---|---|---|",
            *rows,
        ]
    else:
        lines.append("No result tables yet.")
    lines.append("")
    for label, groups in (("Machine", machines), ("Packages", packages)):
        for text, names in groups.items():
            which = f" ({', '.join(names)})" if len(groups) > 1 else ""
            lines.append(f"- {label}{which}: {text}")
    if machines:
        lines.append("")
    return "\n".join([*lines, END])


def readme_block(readme: Path | str | None = None) -> str:
    """The provenance block now in the README; InputError when its markers are missing."""
    readme = _readme() if readme is None else readme
    text = Path(readme).read_text()
    match = BLOCK.search(text)
    if match is None:
        raise InputError(f"{Path(readme).name}: no provenance block between {BEGIN!r} and {END!r}")
    return match.group(0)


def update_readme(readme: Path | str | None = None, results_dir: Path | str | None = None) -> bool:
    """Rewrite the README's provenance block from the sidecars; True when it changed."""
    readme = Path(_readme() if readme is None else readme)
    old = readme_block(readme)
    new = results_block(results_dir)
    if new == old:
        return False
    readme.write_text(readme.read_text().replace(old, new))
    return True


def main(argv: Sequence[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="tools/provenance.py", description=(__doc__ or "").split("\n\n")[0])
    sub = parser.add_subparsers(dest="command", required=True)
    sub.add_parser("show", help="print the record a result saved now would carry, as JSON")
    clean = sub.add_parser(
        "check-clean", help="exit 1 if the tree differs from its commit (for make figures)"
    )
    clean.add_argument("--root", type=Path, default=None)
    readme = sub.add_parser("readme", help="write the README's provenance block from the result sidecars")
    readme.add_argument("--readme", type=Path, default=None)
    readme.add_argument("--results", type=Path, default=None)
    readme.add_argument("--check", action="store_true", help="only check: exit 1 if the block is out of date")
    args = parser.parse_args(argv)
    try:
        if args.command == "show":
            print(json.dumps(collect().to_dict(), indent=2, ensure_ascii=False))
        elif args.command == "check-clean":
            return _check_clean(args.root)
        elif args.check:
            if readme_block(args.readme) != results_block(args.results):
                print(
                    f"{(args.readme or _readme()).name}: the provenance block is out of date; run "
                    "`python tools/provenance.py readme`",
                    file=sys.stderr,
                )
                return 1
        elif update_readme(args.readme, args.results):
            print(f"{(args.readme or _readme()).name}: provenance block updated")
    except InputError as e:
        print(f"error: {e}", file=sys.stderr)
        return 2
    return 0


def _check_clean(root: Path | None) -> int:
    root = paths.project_root() if root is None else root
    git = git_state(root)
    if git.commit is None:
        print(f"{root}: not a git checkout; the results will record no commit", file=sys.stderr)
        return 0
    if not git.changed:
        return 0
    shown = ", ".join(git.changed[:5]) + (f" and {len(git.changed) - 5} more" if len(git.changed) > 5 else "")
    print(
        f"refusing to overwrite the committed results: the tree differs from commit {git.commit[:12]} "
        f"({shown}); commit first, or run with ALLOW_DIRTY=1 to record a dirty tree",
        file=sys.stderr,
    )
    return 1


if __name__ == "__main__":
    sys.exit(main())
