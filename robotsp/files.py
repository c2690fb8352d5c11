"""Writing outputs all or nothing: every file goes to a temporary sibling first and is renamed into
place only when every output of the run was written; outputs are checked first (not empty, not an input,
not each other) and written with the user's umask, through symlinks."""

from __future__ import annotations

import os
import tempfile
from collections.abc import Mapping
from pathlib import Path

from .errors import InputError, OutputError


def check_writable(path, option: str = "output") -> Path:
    """``path`` as a Path if it is not empty, its folder exists and it is not a folder itself; InputError
    naming ``option`` otherwise. A symlink is written through: the file it points to is replaced."""
    if path is None or not str(path).strip():
        raise InputError(f"{option}: an empty path names no file")
    p = Path(path)
    target = p.resolve()
    if target.is_dir():
        raise InputError(f"{option} {p} is a directory, not a file")
    if not target.parent.is_dir():
        raise InputError(f"{option} {p}: folder {target.parent} does not exist")
    return p


def check_outputs(outputs: Mapping[str, object], inputs=()) -> None:
    """Each given output (option -> path; None = not given) writable, none the same file as an input or
    as another output (paths resolved, symlinks followed); InputError naming the option otherwise."""
    seen: dict[Path, str] = {}
    sources = {Path(i).resolve(): str(i) for i in inputs if i is not None and str(i) and Path(i).exists()}
    for option, path in outputs.items():
        if path is None:
            continue
        target = check_writable(path, option).resolve()
        if target in sources:
            raise InputError(f"{option} {path} is the input {sources[target]}: it would be overwritten")
        if target in seen:
            raise InputError(f"{option} {path} is the same file as {seen[target]}")
        seen[target] = f"{option} {path}"


def _umask() -> int:
    mask = os.umask(0o022)
    os.umask(mask)
    return mask


def write_all(outputs: Mapping[Path, str | bytes]) -> None:
    """Write every (path, content) pair atomically: all files appear, or none does. Files get the mode a
    new file gets (0666 less the umask); a symlink is written through (its target is replaced). An output
    that cannot be written is an OutputError naming it."""
    staged: list[tuple[str, Path, Path]] = []
    mode = 0o666 & ~_umask()
    path = None
    try:
        for path, content in outputs.items():
            target = check_writable(path).resolve()
            fd, tmp = tempfile.mkstemp(dir=target.parent, prefix=f".{target.name}.", suffix=".tmp")
            staged.append((tmp, target, Path(path)))
            with os.fdopen(fd, "wb") as fh:
                os.fchmod(fh.fileno(), mode)
                fh.write(content.encode() if isinstance(content, str) else content)
        for tmp, target, given in staged:
            path = given
            os.replace(tmp, target)
    except OSError as e:
        raise OutputError(f"output {path} could not be written: {e.strerror or e}") from None
    finally:
        for tmp, _, _ in staged:
            if os.path.exists(tmp):
                os.unlink(tmp)
