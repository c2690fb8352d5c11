"""Collision pairs an arm needs no check for, derived from its URDF as MoveIt's Setup Assistant does, and the
SRDF that lists them.

Without an SRDF, a link pair is not checked when the links are adjacent (joined by a joint, through links
without geometry), in contact at home ("default"), or in collision in at least ``always_fraction`` of a
seeded sample of configurations within the limits ("always"); pairs never in collision over the sample
("never") are skipped only when asked, as MoveIt does, since a sample can miss a rare collision. An
obstacle a link rests on at home (a floor, a base plate, a pedestal: in contact, sunk in no deeper than
RESTING_DEPTH) is not checked against that link when the link is fixed to the world or stays in contact over
the whole sample. Deterministic: the sample is
drawn from ``seed``."""

from __future__ import annotations

import xml.etree.ElementTree as ET
from dataclasses import dataclass
from enum import Enum
from xml.sax.saxutils import quoteattr

import numpy as np
import pinocchio as pin

from .errors import InputError
from .validate import integer, number

#: configurations sampled for the "always" / "never" / resting tests (MoveIt's default density is 10,000;
#: 1,000 keeps loading a robot under a second while a pair colliding in 95 % of them is still found)
DEFAULT_SAMPLES = 1000
#: a pair colliding in at least this fraction of the sample is "always" in collision (MoveIt's 95 %)
ALWAYS_FRACTION = 0.95


#: m: a link rests on an obstacle it touches at home when it sinks into it no deeper than this
RESTING_DEPTH = 5e-3


class Reason(Enum):
    """Why a pair is not checked (the ``reason`` attribute of an SRDF's ``disable_collisions``)."""

    ADJACENT = "Adjacent"
    DEFAULT = "Default"
    ALWAYS = "Always"
    NEVER = "Never"
    RESTING = "Resting"  # an obstacle the link rests on at home (not in an SRDF: the cell's, not the arm's)


@dataclass(frozen=True)
class DisabledPair:
    """Two collision groups (links, or a link and an obstacle) left unchecked, and why."""

    first: str
    second: str
    reason: Reason


@dataclass(frozen=True)
class PairSettings:
    """How pairs are derived: ``samples`` configurations drawn with ``seed``, ``always_fraction`` of them in
    collision for "always", ``skip_never`` to drop pairs never in collision, ``margin`` (m) of contact."""

    samples: int = DEFAULT_SAMPLES
    seed: int = 0
    always_fraction: float = ALWAYS_FRACTION
    skip_never: bool = False
    margin: float = 1e-3

    def __post_init__(self):
        integer(self.samples, "pair derivation: samples", low=1)
        integer(self.seed, "pair derivation: seed", low=0)
        number(self.always_fraction, "pair derivation: always_fraction", low=0.0, low_open=True, high=1.0)
        number(self.margin, "pair derivation: margin (m)", low=0.0)
        if not isinstance(self.skip_never, bool):
            raise InputError(f"pair derivation: skip_never must be true or false, got {self.skip_never!r}")


def sample_configurations(lower, upper, n: int, seed: int) -> np.ndarray:
    """(n, d) configurations uniform within the limits (±π where a joint has none), drawn from ``seed``."""
    lo = np.where(np.isfinite(lower), lower, -np.pi)
    hi = np.where(np.isfinite(upper), upper, np.pi)
    return np.random.default_rng(seed).uniform(lo, hi, size=(n, len(lo)))


def _collisions(model, cmodel, pairs, Q, margin: float) -> np.ndarray:
    """Bool (len(Q), len(pairs)): which geometry pairs (i, j) are closer than ``margin`` at each q."""
    cm = cmodel.copy()
    cm.removeAllCollisionPairs()
    for i, j in pairs:
        cm.addCollisionPair(pin.CollisionPair(int(i), int(j)))
    gdata = cm.createData()
    for request in gdata.collisionRequests:
        request.security_margin = margin
    data = model.createData()
    out = np.zeros((len(Q), len(pairs)), dtype=bool)
    for n, q in enumerate(Q):
        pin.computeCollisions(model, data, cm, gdata, q, False)
        out[n] = [r.isCollision() for r in gdata.collisionResults]
    return out


def _distances(model, cmodel, pairs, q) -> np.ndarray:
    """Signed distances (m, negative when they overlap) of the geometry pairs (i, j) at q."""
    cm = cmodel.copy()
    cm.removeAllCollisionPairs()
    for i, j in pairs:
        cm.addCollisionPair(pin.CollisionPair(int(i), int(j)))
    gdata = cm.createData()
    pin.computeDistances(model, model.createData(), cm, gdata, np.asarray(q, float))
    return np.array([r.min_distance for r in gdata.distanceResults])


def _adjacent(model, cmodel, i: int, j: int) -> bool:
    """Whether geometries i and j hang on joints joined directly (through joints carrying no geometry)."""
    carrying = {g.parentJoint for g in cmodel.geometryObjects}
    a, b = cmodel.geometryObjects[i].parentJoint, cmodel.geometryObjects[j].parentJoint

    def up(k: int) -> int:
        k = model.parents[k]
        while k != 0 and k not in carrying:
            k = model.parents[k]
        return k

    return (a != 0 and up(a) == b) or (b != 0 and up(b) == a)


def derive_pairs(
    model, cmodel, groups, home, lower, upper, *, links: bool = True, settings: PairSettings = PairSettings()
) -> tuple[DisabledPair, ...]:
    """The pairs of collision groups among ``cmodel``'s collision pairs that need no check. ``groups``
    names each geometry's group (a link, ``tool``, ``obstacle:<name>``); with ``links`` the link pairs are
    derived (adjacent, default, always, never), else only the obstacles links rest on."""
    pairs = [(cp.first, cp.second) for cp in cmodel.collisionPairs]
    is_obstacle = [g.startswith("obstacle:") for g in groups]
    is_link = [not o and g != "tool" for g, o in zip(groups, is_obstacle)]
    disabled: dict[frozenset, DisabledPair] = {}

    def disable(i, j, reason):
        key = frozenset((groups[i], groups[j]))
        disabled.setdefault(key, DisabledPair(*sorted((groups[i], groups[j])), reason))

    link_pairs = [(i, j) for i, j in pairs if links and is_link[i] and is_link[j]]
    for i, j in link_pairs:
        if _adjacent(model, cmodel, i, j):
            disable(i, j, Reason.ADJACENT)
    resting = [(i, j) for i, j in pairs if (is_obstacle[i] and is_link[j]) or (is_link[i] and is_obstacle[j])]
    open_pairs = [p for p in link_pairs if frozenset((groups[p[0]], groups[p[1]])) not in disabled]
    home = np.asarray(home, float)[None]
    at_home = _collisions(model, cmodel, open_pairs + resting, home, settings.margin)[0]
    for (i, j), hit in zip(open_pairs, at_home):
        if hit:
            disable(i, j, Reason.DEFAULT)
    touching = [p for p, hit in zip(resting, at_home[len(open_pairs) :]) if hit]
    if touching:  # resting on, not sunk into: a link inside an obstacle is a collision
        depth = _distances(model, cmodel, touching, home[0])
        touching = [p for p, d in zip(touching, depth) if d >= -RESTING_DEPTH]
    fixed = [p for p in touching if cmodel.geometryObjects[p[is_obstacle[p[0]]]].parentJoint == 0]
    for i, j in fixed:
        disable(i, j, Reason.RESTING)
    moving = [p for p in touching if p not in fixed]
    open_pairs = [p for p in open_pairs if frozenset((groups[p[0]], groups[p[1]])) not in disabled]
    if not open_pairs and not moving:
        return tuple(disabled.values())
    Q = sample_configurations(lower, upper, settings.samples, settings.seed)
    fraction = _collisions(model, cmodel, open_pairs + moving, Q, settings.margin).mean(axis=0)
    for (i, j), f in zip(open_pairs, fraction):
        if f >= settings.always_fraction:
            disable(i, j, Reason.ALWAYS)
    hit = {frozenset((groups[i], groups[j])) for (i, j), f in zip(open_pairs, fraction) if f > 0}
    for i, j in open_pairs if settings.skip_never else ():
        if frozenset((groups[i], groups[j])) not in hit:
            disable(i, j, Reason.NEVER)
    for (i, j), f in zip(moving, fraction[len(open_pairs) :]):
        if f == 1.0:
            disable(i, j, Reason.RESTING)
    return tuple(sorted(disabled.values(), key=lambda p: (p.reason.value, p.first, p.second)))


def srdf_text(robot: str, pairs, *, samples: int, seed: int) -> str:
    """An SRDF listing the disabled link pairs with their reasons (resting obstacles as comments: they belong
    to the cell, not to the arm), for a user to read, edit and pass back (``--srdf``, ``robot.srdf``)."""
    links = [p for p in pairs if p.reason is not Reason.RESTING]
    lines = [
        '<?xml version="1.0"?>',
        f"<!-- Link pairs robotsp does not check for collisions, derived from the URDF ({samples} "
        f"configurations sampled with seed {seed}).",
        "     Adjacent: joined by a joint; Default: in contact at home; Always: in collision in at least "
        f"{ALWAYS_FRACTION:.0%} of the sample;",
        "     Never: never in collision over the sample. Delete a line to have its pair checked. -->",
        f"<robot name={quoteattr(robot)}>",
        *(
            f"  <disable_collisions link1={quoteattr(p.first)} link2={quoteattr(p.second)} "
            f"reason={quoteattr(p.reason.value)}/>"
            for p in links
        ),
        *(
            f"  <!-- resting at home, derived again at load: {p.first} on {p.second} -->"
            for p in pairs
            if p.reason is Reason.RESTING
        ),  # fmt: skip
        "</robot>",
    ]
    return "\n".join(lines) + "\n"


def read_srdf_pairs(path) -> list[DisabledPair]:
    """The ``disable_collisions`` entries of an SRDF file (reason ``Default`` where none is given)."""
    try:
        root = ET.parse(path).getroot()
    except (ET.ParseError, OSError) as e:
        raise InputError(f"SRDF {path} cannot be read: {e}") from None
    by_value = {r.value: r for r in Reason}
    out = []
    for d in root.iter("disable_collisions"):
        a, b = d.get("link1"), d.get("link2")
        if not a or not b:
            raise InputError(f"SRDF {path}: a disable_collisions entry needs link1 and link2")
        out.append(DisabledPair(a, b, by_value.get(d.get("reason", "Default"), Reason.DEFAULT)))
    return out
