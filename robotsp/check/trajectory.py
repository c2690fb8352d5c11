"""The trajectory file: a CSV of times, joint positions and leg indices, read strictly (every field a plain
decimal number, finite and of sane magnitude) together with the rounding each column was written with."""

from __future__ import annotations

import re
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ..errors import InputError, read_text, shown

#: the largest rounding allowance any column gets (s or rad), however coarsely it was written: a file
#: written with fewer than 5 decimals is checked as if it had 5
MAX_RESOLUTION = 5e-6
#: the largest magnitude of a time (s) or joint position (rad) the file may hold
MAX_MAGNITUDE = 1e6
#: the largest leg index
MAX_SEGMENT = 10**6
_NUMBER = r"[+-]?(?:[0-9]+(?:\.[0-9]*)?|\.[0-9]+)(?:[eE][+-]?[0-9]{1,3})?"
_COLUMN = re.compile(rf"(?:{_NUMBER}\n)*{_NUMBER}")
_WHOLE = re.compile(r"(?:[0-9]{1,7}\n)*[0-9]{1,7}")


@dataclass(frozen=True, eq=False)
class Samples:
    """A sampled trajectory: times (N,), positions (N, d), leg index (N,), and the half-unit of the last
    decimal written for the times and for each joint's column (how far rounding can have moved a value);
    validated: finite, matching shapes, allowances in [0, MAX_RESOLUTION]."""

    t: np.ndarray
    q: np.ndarray
    segment: np.ndarray
    t_resolution: float = 0.0
    q_resolution: np.ndarray | float = 0.0

    def __post_init__(self):
        t, q = np.asarray(self.t), np.asarray(self.q)
        seg = np.asarray(self.segment)
        if t.dtype.kind not in "iuf" or q.dtype.kind not in "iuf" or seg.dtype.kind not in "iu":
            raise InputError("samples: t and q must be arrays of numbers and segment of whole numbers")
        if t.ndim != 1 or len(t) == 0 or q.ndim != 2 or q.shape[0] != len(t) or seg.shape != t.shape:
            raise InputError(
                f"samples: t (N,), q (N, d) and segment (N,) with N >= 1; got shapes "
                f"{t.shape}, {q.shape}, {seg.shape}"
            )
        if q.shape[1] == 0:
            raise InputError("samples: q has no joint columns")
        t, q = t.astype(float), q.astype(float)
        if not (np.isfinite(t).all() and np.isfinite(q).all()):
            raise InputError("samples: t and q must be finite")
        res_q = np.broadcast_to(np.asarray(self.q_resolution, float), (q.shape[1],)).copy()
        res_t = float(self.t_resolution)
        if not (0 <= res_t <= MAX_RESOLUTION and ((res_q >= 0) & (res_q <= MAX_RESOLUTION)).all()):
            raise InputError(f"samples: rounding allowances must lie in [0, {MAX_RESOLUTION:g}]")
        for k, v in (("t", t), ("q", q), ("segment", seg.astype(np.int64)), ("q_resolution", res_q)):
            object.__setattr__(self, k, v)
        object.__setattr__(self, "t_resolution", res_t)


def column_resolution(tokens: list[str]) -> float:
    """Half a unit of the last digit written, the coarsest over a column's values (``1.5e-3``: 5e-5),
    at most MAX_RESOLUTION."""
    worst = 0.0
    for tok in set(tokens):
        mant, _, exp = tok.lower().partition("e")
        decimals = len(mant) - mant.index(".") - 1 if "." in mant else 0
        worst = max(worst, 0.5 * 10.0 ** (int(exp or 0) - decimals))
        if worst >= MAX_RESOLUTION:
            return MAX_RESOLUTION
    return worst


def _fault(where: str, name: str, column: list[str], pattern: re.Pattern) -> InputError:
    """The first field of a column that is not a number of the kind the pattern accepts."""
    for k, tok in enumerate(column):
        if not pattern.fullmatch(tok):
            what = "a leg index (a whole number)" if pattern is _WHOLE else "a plain decimal number"
            return InputError(f"{where}: line {k + 2}: field {name} is not {what}: {shown(tok)}")
    return InputError(f"{where}: field {name} is malformed")


def parse_trajectory(text: str, where: str = "trajectory file") -> Samples:
    """Samples from the text of a trajectory CSV (header ``t,q1..qd,segment``); InputError naming the
    line and field of the first fault."""
    lines = text.splitlines()
    header = [h.strip() for h in lines[0].split(",")] if lines else []
    d = len(header) - 2
    if d < 1 or header != ["t", *[f"q{k + 1}" for k in range(d)], "segment"]:
        raise InputError(f"{where}: header must be t,q1,...,qd,segment; got {shown(lines[:1])}")
    rows = [[c.strip() for c in ln.split(",")] for ln in lines[1:] if ln.strip()]
    if not rows:
        raise InputError(f"{where} has no samples")
    for k, r in enumerate(rows):
        if len(r) != d + 2:
            raise InputError(f"{where}: line {k + 2} has {len(r)} fields, expected {d + 2}")
    cols = [list(c) for c in zip(*rows)]
    for name, col in zip(header[:-1], cols[:-1]):
        if not _COLUMN.fullmatch("\n".join(col)):
            raise _fault(where, name, col, re.compile(_NUMBER))
    if not _WHOLE.fullmatch("\n".join(cols[-1])):
        raise _fault(where, "segment", cols[-1], _WHOLE)
    data = np.array(cols[:-1], dtype=float).T
    big = ~(np.abs(data) < MAX_MAGNITUDE)
    if big.any():
        n, k = np.argwhere(big)[0]
        raise InputError(
            f"{where}: line {n + 2}: field {header[k]} is {shown(cols[k][n])}, beyond ±{MAX_MAGNITUDE:g}"
        )
    seg = np.array(cols[-1], dtype=np.int64)
    if (seg > MAX_SEGMENT).any():
        n = int(np.flatnonzero(seg > MAX_SEGMENT)[0])
        raise InputError(f"{where}: line {n + 2}: segment {seg[n]} is beyond {MAX_SEGMENT:,}")
    return Samples(
        data[:, 0], data[:, 1:], seg, column_resolution(cols[0]), [column_resolution(c) for c in cols[1:-1]]
    )


def read_trajectory(path) -> Samples:
    """Read a trajectory CSV (as ``robotsp solve --trajectory`` writes it); InputError naming the file,
    line and field of a fault."""
    path = Path(path)
    return parse_trajectory(read_text(path, "trajectory file"), f"trajectory file {path}")
