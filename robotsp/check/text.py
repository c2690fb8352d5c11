"""The text of a file the verifier reads, or one InputError naming the file and what is wrong with it."""

from __future__ import annotations

from pathlib import Path

from ..errors import InputError


def read_text(path: Path, kind: str) -> str:
    """The UTF-8 text of ``path``; InputError naming it as a ``kind`` file if it is missing or not UTF-8."""
    if not path.is_file():
        raise InputError(f"{kind} file {path} does not exist or is not a file")
    try:
        return path.read_bytes().decode("utf-8")
    except UnicodeDecodeError as e:
        raise InputError(f"{kind} file {path} is not UTF-8 text (byte {e.start})") from None
