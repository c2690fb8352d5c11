"""A solution's sampled trajectory as files: CSV (``t,q1..qd,segment``, what ``robotsp check`` reads), a ROS 2
``trajectory_msgs/JointTrajectory`` as YAML (the message's fields, as ``ros2 topic pub`` takes them), or that
message in an MCAP file (CDR-encoded, as Foxglove and ``ros2 bag play`` read it; no ROS install needed).

Every format carries the same samples: times rounded once to whole nanoseconds (the message's resolution),
positions, velocities and accelerations of the timed legs at those times."""

from __future__ import annotations

import io
from dataclasses import dataclass
from enum import Enum
from pathlib import Path

import numpy as np

from .errors import InputError

#: the topic an MCAP file's message is published on
TOPIC = "/joint_trajectory"
DATATYPE = "trajectory_msgs/msg/JointTrajectory"
_SEP = "=" * 80
#: the message definition in ROS 2's concatenated form (the schema of the MCAP channel)
MSGDEF = f"""std_msgs/Header header
string[] joint_names
JointTrajectoryPoint[] points
{_SEP}
MSG: std_msgs/Header
builtin_interfaces/Time stamp
string frame_id
{_SEP}
MSG: builtin_interfaces/Time
int32 sec
uint32 nanosec
{_SEP}
MSG: trajectory_msgs/JointTrajectoryPoint
float64[] positions
float64[] velocities
float64[] accelerations
float64[] effort
builtin_interfaces/Duration time_from_start
{_SEP}
MSG: builtin_interfaces/Duration
int32 sec
uint32 nanosec
"""


class TrajectoryFormat(Enum):
    """The file kinds ``--trajectory`` writes, chosen by the file's suffix."""

    CSV = ".csv"
    YAML = ".yaml"
    MCAP = ".mcap"

    @classmethod
    def of(cls, path) -> TrajectoryFormat:
        suffix = Path(path).suffix.lower()
        suffix = ".yaml" if suffix == ".yml" else suffix
        for f in cls:
            if f.value == suffix:
                return f
        raise InputError(
            f"--trajectory {path}: unknown file kind {suffix or '(no suffix)'}; "
            f"use {', '.join(f.value for f in cls)}"
        )


@dataclass(frozen=True, eq=False)
class Samples:
    """A trajectory sampled: times in nanoseconds (N,), positions, velocities, accelerations (N, d), the
    leg of each sample (N,) and the joint names (d,)."""

    time_ns: np.ndarray
    positions: np.ndarray
    velocities: np.ndarray
    accelerations: np.ndarray
    segment: np.ndarray
    joint_names: tuple[str, ...]


def sample(solution, joint_names, dt: float = 0.005, *, partial: bool = False) -> Samples:
    """The samples of a complete solution's legs joined end to end, spaced by at most ``dt`` (s) in each
    leg (the first sample of a leg is the last of the one before, so it is left out); ``partial``: the
    planned legs of an incomplete one, end to end."""
    t, q, seg = solution.sample(dt, partial=partial)
    vel, acc = np.empty_like(q), np.empty_like(q)
    start = 0.0
    for k, leg in enumerate(solution.legs):
        if getattr(leg, "failed", False):
            continue
        m = seg == k
        local = t[m] - start
        vel[m], acc[m] = leg.trajectory.velocities(local), leg.trajectory.accelerations(local)
        start += leg.trajectory.duration
    names = tuple(joint_names)
    if len(names) != q.shape[1]:
        raise InputError(f"{len(names)} joint names for a trajectory of {q.shape[1]} joints")
    return Samples(np.round(t * 1e9).astype(np.int64), q, vel, acc, seg.astype(int), names)


def _seconds(ns: np.ndarray) -> list[str]:
    """Nanosecond counts as exact decimal seconds (9 digits)."""
    return [f"{n // 1_000_000_000}.{n % 1_000_000_000:09d}" for n in ns.tolist()]


def csv_text(s: Samples) -> str:
    """Header ``t,q1..qd,segment``; times to the nanosecond, positions to 1e-9 rad (or m)."""
    d = s.positions.shape[1]
    header = ",".join(["t"] + [f"q{k + 1}" for k in range(d)] + ["segment"])
    rows = [
        f"{t},{','.join(f'{v:.9f}' for v in q)},{g}"
        for t, q, g in zip(_seconds(s.time_ns), s.positions.tolist(), s.segment.tolist())
    ]
    return "\n".join([header, *rows]) + "\n"


def _flow(values) -> str:
    return "[" + ", ".join(repr(float(v)) for v in values) + "]"


def yaml_text(s: Samples) -> str:
    """The JointTrajectory message as YAML (floats written to round-trip exactly)."""
    names = ", ".join(f"'{n}'" for n in s.joint_names)
    lines = [
        "header:",
        "  stamp: {sec: 0, nanosec: 0}",
        "  frame_id: ''",
        f"joint_names: [{names}]",
        "points:",
    ]
    for n, q, v, a in zip(s.time_ns.tolist(), s.positions, s.velocities, s.accelerations):
        lines += [
            f"- positions: {_flow(q)}",
            f"  velocities: {_flow(v)}",
            f"  accelerations: {_flow(a)}",
            "  effort: []",
            f"  time_from_start: {{sec: {n // 1_000_000_000}, nanosec: {n % 1_000_000_000}}}",
        ]
    return "\n".join(lines) + "\n"


def message(s: Samples) -> dict:
    """The JointTrajectory message as the mapping mcap-ros2's encoder takes."""
    return {
        "header": {"stamp": {"sec": 0, "nanosec": 0}, "frame_id": ""},
        "joint_names": list(s.joint_names),
        "points": [
            {
                "positions": q.tolist(),
                "velocities": v.tolist(),
                "accelerations": a.tolist(),
                "effort": [],
                "time_from_start": {"sec": n // 1_000_000_000, "nanosec": n % 1_000_000_000},
            }
            for n, q, v, a in zip(s.time_ns.tolist(), s.positions, s.velocities, s.accelerations)
        ],
    }


def mcap_bytes(s: Samples) -> bytes:
    """An MCAP file holding the JointTrajectory message once, on TOPIC, at log time 0."""
    from mcap_ros2.writer import Writer

    out = io.BytesIO()
    writer = Writer(out)
    schema = writer.register_msgdef(DATATYPE, MSGDEF)
    writer.write_message(TOPIC, schema, message(s), log_time=0, publish_time=0)
    writer.finish()
    return out.getvalue()


def trajectory_file(path, s: Samples) -> str | bytes:
    """The content of ``path`` for the samples, in the format its suffix names."""
    kind = TrajectoryFormat.of(path)
    if kind is TrajectoryFormat.CSV:
        return csv_text(s)
    if kind is TrajectoryFormat.YAML:
        return yaml_text(s)
    return mcap_bytes(s)
