"""How a result was made: the git commit (and whether the tree differed from it), the notebook and its
parameters, Python and the key packages' versions, the machine, the date and the run's wall time.

Every results table gets a JSON sidecar with this record and every figure the commit in its metadata, so
that a committed figure names the code, environment and machine behind it. A notebook hands over its
parameters and start time with ``provenance.start("<notebook>", globals())`` right after its parameters
(papermill's injected values included); the run is held in a context variable, not a module global.
``tools/provenance.py`` prints the record, checks the tree is clean for ``make figures`` and writes the
README's provenance block from the sidecars."""

from __future__ import annotations

import ast
import contextvars
import hashlib
import importlib.metadata
import json
import math
import os
import platform
import re
import subprocess
import time
from collections.abc import Mapping
from dataclasses import MISSING, dataclass, field, fields
from datetime import UTC, datetime
from numbers import Integral, Real
from pathlib import Path
from types import MappingProxyType
from typing import Any

from . import paths
from .errors import InputError

__all__ = [
    "GENERATED",
    "KEY_PACKAGES",
    "GitState",
    "Provenance",
    "Run",
    "collect",
    "current",
    "figure_metadata",
    "git_state",
    "read_sidecar",
    "sidecar_path",
    "start",
    "write_sidecar",
]

#: distributions whose versions every record carries (those installed)
KEY_PACKAGES = (
    "numpy",
    "scipy",
    "pandas",
    "matplotlib",
    "pin",
    "coal",
    "ompl",
    "toppra",
    "pyscipopt",
    "elkai",
    "pyvrp",
    "eaik",
    "numba",
    "robotsp",
)
#: what `make figures` itself writes: changes there (and in the README's provenance block) leave a tree clean
GENERATED = ("data/results", "figures")
BEGIN = "<!-- provenance:begin (written by `make figures` from data/results/*.json; do not edit) -->"
END = "<!-- provenance:end -->"
SCHEMA = 1
_HEX40 = re.compile(r"[0-9a-f]{40}")
_HEX64 = re.compile(r"[0-9a-f]{64}")
BLOCK = re.compile(re.escape(BEGIN) + r"\n.*?" + re.escape(END), re.DOTALL)


# ---------------------------------------------------------------------------------------------- git


@dataclass(frozen=True)
class GitState:
    """The checkout's HEAD commit and its tracked changes outside GENERATED; commit None when ``root`` is
    not the top of a git work tree (an installed package, an unpacked archive)."""

    commit: str | None
    changed: tuple[str, ...] = ()

    @property
    def dirty(self) -> bool | None:
        return None if self.commit is None else bool(self.changed)

    def describe(self) -> str:
        if self.commit is None:
            return "no git commit"
        return f"commit {self.commit} ({'dirty' if self.changed else 'clean'} tree)"


def _git(root: Path, *args: str) -> str | None:
    # status may refresh the index (it skips that when another git holds the lock): left stale, racily clean
    # notebooks would go through the nbstripout filter again on every call
    try:
        out = subprocess.run(
            ["git", "-C", str(root), *args], check=False, capture_output=True, text=True, timeout=120
        )
    except (OSError, subprocess.TimeoutExpired):
        return None
    return out.stdout if out.returncode == 0 else None


def git_state(root: Path | str | None = None) -> GitState:
    """HEAD and the tracked files that differ from it (staged or not), ignoring untracked files, the
    GENERATED folders and README.md's provenance block; ``root`` defaults to the project root."""
    if root is None:
        try:
            root = paths.project_root()
        except InputError:  # not run from a project checkout: nothing to record
            return GitState(None)
    root = Path(root).resolve()
    top = _git(root, "rev-parse", "--show-toplevel")
    commit = _git(root, "rev-parse", "--verify", "-q", "HEAD")
    if top is None or Path(top.strip()).resolve() != root or commit is None:
        return GitState(None)
    status = _git(
        root,
        "status",
        "--porcelain=v1",
        "-z",
        "--untracked-files=no",
        "--",
        ".",
        *(f":(exclude){g}" for g in GENERATED),
    )
    entries = (status or "").split("\0")
    changed, i = [], 0
    while i < len(entries):
        entry = entries[i]
        i += 1
        if len(entry) < 4:
            continue
        changed.append(entry[3:])
        if entry[0] in "RC":  # a rename or copy is followed by its source path
            i += 1
    if "README.md" in changed and _same_outside_block(root):
        changed.remove("README.md")
    return GitState(commit.strip(), tuple(changed))


def _same_outside_block(root: Path) -> bool:
    """Whether README.md differs from HEAD's only inside the provenance block."""
    committed = _git(root, "show", "HEAD:README.md")
    try:
        current = (root / "README.md").read_text()
    except OSError:
        return False
    return committed is not None and BLOCK.sub(BEGIN, committed) == BLOCK.sub(BEGIN, current)


# ---------------------------------------------------------------------------------------------- notebook runs


@dataclass(frozen=True)
class Run:
    """A notebook run: its name, its parameters' values at the start and when it started."""

    notebook: str
    parameters: Mapping[str, Any]
    started: str
    clock: float = field(repr=False)  # time.monotonic() at the start

    def wall_time(self) -> float:
        return round(time.monotonic() - self.clock, 3)


#: the run started last in this context (a notebook's kernel), read by ``collect``
RUN: contextvars.ContextVar[Run | None] = contextvars.ContextVar("robotsp_provenance_run", default=None)


def start(notebook: str | Path, namespace: Mapping[str, Any]) -> Run:
    """Begin a run of ``notebook`` (a name in notebooks/ or a path): the names assigned in its cell tagged
    ``parameters``, valued from ``namespace`` (the notebook's ``globals()`` after papermill's injection), and
    the start time. Results and figures saved afterwards in this process carry them."""
    path = Path(notebook)
    if path.suffix != ".ipynb":
        path = paths.project_path("notebooks") / f"{notebook}.ipynb"
    if not isinstance(namespace, Mapping):
        raise InputError(f"namespace must be a mapping such as globals(), got {type(namespace).__name__}")
    names = _parameter_names(path)
    missing = [name for name in names if name not in namespace]
    if missing:
        raise InputError(f"{path.name}: parameter {missing[0]!r} is not defined in the namespace")
    parameters = {name: _jsonable(namespace[name]) for name in names}
    run = Run(path.stem, MappingProxyType(parameters), _now(), time.monotonic())
    RUN.set(run)
    return run


def current() -> Run | None:
    """The run started last in this context, if any."""
    return RUN.get()


def _parameter_names(path: Path) -> list[str]:
    """The names the notebook's cell tagged ``parameters`` assigns, in order: the names papermill reads (a
    test holds them equal for every notebook). Not papermill's own reader: importing papermill (nbformat,
    jsonschema's grammars) takes seconds in every kernel."""
    nb = _read_json(path, f"notebook {path} does not exist", f"notebook {path}")
    cells = [c for c in nb.get("cells", []) if "parameters" in c.get("metadata", {}).get("tags", [])]
    if len(cells) != 1:
        raise InputError(f"notebook {path.name} has {len(cells)} cells tagged 'parameters', expected 1")
    source = cells[0].get("source", "")
    try:
        body = ast.parse(source if isinstance(source, str) else "".join(source)).body
    except SyntaxError as e:
        lineno = e.lineno
        raise InputError(f"notebook {path.name}: its parameters cell is not Python (line {lineno})") from None
    targets = [t for node in body if isinstance(node, ast.Assign) for t in node.targets]
    targets += [node.target for node in body if isinstance(node, ast.AnnAssign)]
    targets.sort(key=lambda t: (t.lineno, t.col_offset))
    return list(dict.fromkeys(t.id for t in targets if isinstance(t, ast.Name)))


def _jsonable(value):
    """A JSON-ready copy: containers recursively, paths as strings, numpy scalars as Python numbers,
    non-finite floats and anything else as their repr."""
    if value is None or isinstance(value, (bool, str)):
        return value
    if isinstance(value, Integral):
        return int(value)
    if isinstance(value, Real):
        return float(value) if math.isfinite(value) else repr(float(value))
    if isinstance(value, Path):
        return str(value)
    if isinstance(value, Mapping):
        return {str(k): _jsonable(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [_jsonable(v) for v in value]
    return repr(value)


def _plain(value):
    """A copy with read-only mappings turned back into dicts (for json)."""
    if isinstance(value, Mapping):
        return {k: _plain(v) for k, v in value.items()}
    if isinstance(value, list):
        return [_plain(v) for v in value]
    return value


def _now() -> str:
    return datetime.now(UTC).isoformat(timespec="seconds").replace("+00:00", "Z")


# ---------------------------------------------------------------------------------------------- the record


@dataclass(frozen=True)
class Provenance:
    """How one result file was made (``file`` and ``sha256`` name it; both None for a record not tied to a
    file). ``cores`` is os.cpu_count(); ``wall_time`` is the seconds from the run's start to the record
    (None outside a run)."""

    commit: str | None
    dirty: bool | None
    notebook: str | None
    parameters: Mapping[str, Any]
    python: str
    packages: Mapping[str, str]
    platform: str
    cpu: str
    cores: int
    date: str
    started: str | None
    wall_time: float | None
    file: str | None = None
    sha256: str | None = None

    def __post_init__(self):
        self._check_git()
        self._check_text()
        self._check_times()
        self._check_maps()
        object.__setattr__(self, "parameters", MappingProxyType(_plain(self.parameters)))
        object.__setattr__(self, "packages", MappingProxyType(dict(self.packages)))

    def _bad(self, name: str, what: str):
        raise InputError(f"provenance: {name} must be {what}, got {getattr(self, name)!r}")

    def _check_git(self) -> None:
        """commit: 40 hex digits or None; dirty: known exactly when the commit is."""
        if self.commit is not None and not (isinstance(self.commit, str) and _HEX40.fullmatch(self.commit)):
            self._bad("commit", "None or 40 lower-case hex digits")
        if (self.dirty is None) != (self.commit is None) or not isinstance(self.dirty, (bool, type(None))):
            self._bad("dirty", "a bool with a commit, None without one")

    def _check_text(self) -> None:
        """Non-empty strings; the file's SHA-256 given exactly with the file."""
        for name in ("python", "platform", "cpu", "date"):
            if not isinstance(getattr(self, name), str) or not getattr(self, name):
                self._bad(name, "a non-empty string")
        for name in ("notebook", "started", "file"):
            value = getattr(self, name)
            if value is not None and not (isinstance(value, str) and value):
                self._bad(name, "None or a non-empty string")
        if self.sha256 is not None and not (isinstance(self.sha256, str) and _HEX64.fullmatch(self.sha256)):
            self._bad("sha256", "None or 64 lower-case hex digits")
        if (self.sha256 is None) != (self.file is None):
            self._bad("sha256", "given exactly when file is")

    def _check_times(self) -> None:
        """ISO dates, a positive core count, a wall time given exactly with the run's start."""
        for name in ("date", "started"):
            if getattr(self, name) is not None and _parse_date(getattr(self, name)) is None:
                self._bad(name, "an ISO 8601 date and time")
        if isinstance(self.cores, bool) or not isinstance(self.cores, Integral) or self.cores < 1:
            self._bad("cores", "a positive integer")
        w = self.wall_time
        if w is not None and (
            isinstance(w, bool) or not isinstance(w, Real) or not math.isfinite(w) or w < 0
        ):
            self._bad("wall_time", "None or a non-negative number of seconds")
        if (w is None) != (self.started is None):
            self._bad("wall_time", "given exactly when started is")

    def _check_maps(self) -> None:
        """Package versions as strings; parameters with string keys and JSON values."""
        if not isinstance(self.packages, Mapping) or not all(
            isinstance(k, str) and isinstance(v, str) for k, v in self.packages.items()
        ):
            self._bad("packages", "a mapping of distribution names to version strings")
        if not isinstance(self.parameters, Mapping) or not all(isinstance(k, str) for k in self.parameters):
            self._bad("parameters", "a mapping with string keys")
        try:
            json.dumps(_plain(self.parameters), allow_nan=False)
        except (TypeError, ValueError):
            self._bad("parameters", "JSON-serialisable")

    @property
    def machine(self) -> str:
        """CPU, cores, OS and Python in one line."""
        return f"{self.cpu}, {self.cores} cores, {self.platform}, Python {self.python}"

    def to_dict(self) -> dict:
        d = {f.name: getattr(self, f.name) for f in fields(self)}
        d["parameters"], d["packages"] = _plain(self.parameters), dict(self.packages)
        return {"schema": SCHEMA, **d}

    @classmethod
    def from_dict(cls, d: Mapping, where: str = "provenance") -> Provenance:
        """The record of a sidecar's dict; InputError naming a missing, unknown or bad key."""
        if not isinstance(d, Mapping):
            raise InputError(f"{where}: expected a JSON object, got {type(d).__name__}")
        if d.get("schema") != SCHEMA:
            raise InputError(f"{where}: key 'schema' must be {SCHEMA}, got {d.get('schema')!r}")
        names = {f.name for f in fields(cls)}
        required = {f.name for f in fields(cls) if f.default is MISSING}
        for key in sorted(required - set(d)):
            raise InputError(f"{where}: missing key {key!r}")
        for key in sorted(set(d) - names - {"schema"}):
            raise InputError(f"{where}: unknown key {key!r}")
        try:
            return cls(**{k: v for k, v in d.items() if k in names})
        except InputError as e:
            raise InputError(f"{where}: {str(e).removeprefix('provenance: ')}") from None


def _parse_date(text: str) -> datetime | None:
    try:
        return datetime.fromisoformat(text)
    except (TypeError, ValueError):
        return None


def _packages() -> dict[str, str]:
    out = {}
    for name in KEY_PACKAGES:
        try:
            out[name] = importlib.metadata.version(name)
        except importlib.metadata.PackageNotFoundError:
            pass
    return out


def _cpu_model() -> str:
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.processor() or platform.machine() or "unknown"


def collect(file: Path | str | None = None) -> Provenance:
    """The record of this moment: git state, the current run (if any), Python, the key packages, the
    machine; with ``file``, its name and SHA-256."""
    git, run = git_state(), current()
    digest = hashlib.sha256(Path(file).read_bytes()).hexdigest() if file is not None else None
    return Provenance(
        commit=git.commit,
        dirty=git.dirty,
        notebook=run.notebook if run else None,
        parameters=_plain(run.parameters) if run else {},
        python=platform.python_version(),
        packages=_packages(),
        platform=platform.platform(),
        cpu=_cpu_model(),
        cores=os.cpu_count() or 1,
        date=_now(),
        started=run.started if run else None,
        wall_time=run.wall_time() if run else None,
        file=Path(file).name if file is not None else None,
        sha256=digest,
    )


# ---------------------------------------------------------------------------------------------- files


def sidecar_path(result: Path | str) -> Path:
    """<name>.json beside <name>.csv."""
    return Path(result).with_suffix(".json")


def write_sidecar(result: Path | str) -> Path:
    """Write the provenance of the result file ``result`` to its sidecar; return the sidecar's path."""
    path = sidecar_path(result)
    path.write_text(
        json.dumps(collect(result).to_dict(), indent=2, allow_nan=False, ensure_ascii=False) + "\n"
    )
    return path


def read_sidecar(path: Path | str) -> Provenance:
    """The record in a sidecar file; InputError naming the file and the key at fault."""
    path = Path(path)
    data = _read_json(path, f"no provenance sidecar {path}", str(path))
    return Provenance.from_dict(data, where=str(path.name))


def _read_json(path: Path, missing: str, what: str):
    """The JSON in ``path``; InputError ``missing`` when it cannot be read, or naming ``what`` when it is not
    JSON."""
    try:
        return json.loads(path.read_text())
    except OSError:
        raise InputError(missing) from None
    except json.JSONDecodeError as e:
        raise InputError(f"{what} is not valid JSON: {e}") from None


def figure_metadata(fmt: str) -> dict[str, str | None]:
    """savefig(metadata=...) naming robotsp's version and commit: PNG text chunks, or the PDF info dict
    (without a creation date, so that a redrawn identical figure is an identical file)."""
    git = git_state()
    text = f"robotsp {_packages().get('robotsp', 'unknown')}, {git.describe()}"
    commit = git.commit or "unknown"
    dirty = "unknown" if git.dirty is None else str(git.dirty).lower()
    if fmt == "png":
        return {"Source": text, "robotsp-commit": commit, "robotsp-dirty": dirty}
    if fmt == "pdf":
        return {
            "Subject": text,
            "Keywords": f"robotsp-commit={commit} robotsp-dirty={dirty}",
            "CreationDate": None,
        }
    return {}
