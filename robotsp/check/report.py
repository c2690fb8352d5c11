"""What the checker finds: violations by kind, the worst use of each limit, and the verdict as text."""

from __future__ import annotations

from dataclasses import dataclass
from enum import Enum

import numpy as np


class ViolationKind(Enum):
    """What a violation breaks."""

    COLLISION = "collision"
    POSITION_LIMIT = "position limit"
    VELOCITY_LIMIT = "velocity limit"
    ACCELERATION_LIMIT = "acceleration limit"
    TARGET = "target"
    TIMING = "timing"


@dataclass(frozen=True)
class Violation:
    """One fault found, with the trajectory time where it first shows (None when not tied to a time)."""

    kind: ViolationKind
    message: str
    time: float | None = None


@dataclass(frozen=True)
class LimitUse:
    """The largest fraction of a limit used (1 = at the limit): by which joint (1-based), when, and the
    allowance the file's rounding gives the value there (same unit as the limit, and as a fraction of the
    limit: ``slack``)."""

    ratio: float
    joint: int
    time: float
    allowance: float = 0.0
    slack: float = 0.0

    @property
    def status(self) -> str:
        """ "within limits", "within limits (rounding)" when only the file's rounding explains a use above
        1, or "over the limit"."""
        if self.ratio <= 1.0:
            return "within limits"
        return "within limits (rounding)" if self.ratio <= 1.0 + self.slack else "over the limit"


def limit_use(ratio: np.ndarray, t: np.ndarray, allowance, limit) -> LimitUse:
    """The worst entry of a (samples, joints) array of limit fractions (NaN counts as the worst)."""
    if ratio.size == 0:
        return LimitUse(0.0, 1, 0.0)
    ratio = np.where(np.isnan(ratio), np.inf, ratio)
    n, k = np.unravel_index(np.argmax(ratio), ratio.shape)
    allowed = float(np.broadcast_to(allowance, ratio.shape)[n, k])
    lim = float(np.broadcast_to(limit, ratio.shape[1:])[k])
    slack = allowed / lim if np.isfinite(lim) and lim > 0 else 0.0
    return LimitUse(float(ratio[n, k]), int(k) + 1, float(t[n]), allowed, slack)


@dataclass(frozen=True)
class CheckReport:
    """The verdict: ``passed`` unless ``violations``; the worst clearance of robot and tool to the
    obstacles (0 in contact, inf without obstacles), the worst limit use, and the targets reached."""

    samples: int
    duration: float
    execution_time: float | None
    clearance: float
    clearance_pair: tuple[str, str] | None
    clearance_time: float | None
    position: LimitUse
    velocity: LimitUse
    acceleration: LimitUse
    targets_reached: int
    targets: int
    checked_pairs: int
    exempt_pairs: tuple[tuple[str, str], ...]
    violations: tuple[Violation, ...]

    @property
    def passed(self) -> bool:
        return not self.violations

    def verdict(self) -> str:
        """The verdict in one line: PASS with what was shown, or FAIL with the first violation."""
        if self.passed:
            return (
                f"verdict: PASS ({self.targets_reached} of {self.targets} targets reached in order, "
                f"no collision over {self.samples} samples, every limit kept)"
            )
        v = self.violations[0]
        return f"verdict: FAIL ({len(self.violations)} violation(s); first: {v.kind.value}: {v.message})"

    def text(self) -> str:
        """The report as a few lines of text, the one-line verdict first."""
        stated = "none" if self.execution_time is None else f"{self.execution_time:.6f} s"
        if self.clearance_pair is None:
            clear = "no obstacles"
        else:
            a, b = self.clearance_pair
            clear = f"{self.clearance * 1000:.4g} mm ({a} – {b}, t = {self.clearance_time:.3f} s)"
        lines = [
            self.verdict(),
            f"samples: {self.samples} over {self.duration:.6f} s; stated execution time {stated}",
            f"collision pairs checked: {self.checked_pairs} (not checked: {len(self.exempt_pairs)})",
            f"worst clearance to obstacles: {clear}",
            "worst limit use (fraction of the limit; ± what rounding in the file allows):",
            *(
                f"  {name:<12} {u.ratio:.4f} {u.status} (q{u.joint}, t = {u.time:.3f} s; "
                f"± {u.allowance:.2g} {unit})"
                for name, u, unit in (
                    ("position", self.position, "rad"),
                    ("velocity", self.velocity, "rad/s"),
                    ("acceleration", self.acceleration, "rad/s²"),
                )
            ),
            f"targets reached in order: {self.targets_reached} of {self.targets}",
        ]
        shown = self.violations[:20]
        lines += [
            f"  {v.kind.value}: {v.message}" + ("" if v.time is None else f" (t = {v.time:.3f} s)")
            for v in shown
        ]
        if len(self.violations) > len(shown):
            lines.append(f"  … and {len(self.violations) - len(shown)} more")
        return "\n".join(lines) + "\n"
