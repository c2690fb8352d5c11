"""Pair derivation on an arm whose collisions are known by hand: a bar turning about z over a full turn
meets a block for one third of the turn (|θ| < 60°), a far link never; the "always" threshold, "never",
"default" at home and adjacency follow; and the VS060 track's forearm–flange hulls touching at home are
reported on stderr."""

import numpy as np
import pinocchio as pin
import pytest

from robotsp.collision_pairs import PairSettings, Reason, derive_pairs

URDF = """<robot name="bar">
  <link name="base"><collision><origin xyz="1.0 0 0"/>
    <geometry><box size="1.0 4.0 0.2"/></geometry></collision></link>
  <joint name="j1" type="revolute"><parent link="base"/><child link="hub"/><axis xyz="0 0 1"/>
    <limit lower="0" upper="0" effort="1" velocity="1"/></joint>
  <link name="hub"><collision><origin xyz="0 0 -2"/>
    <geometry><sphere radius="0.05"/></geometry></collision></link>
  <joint name="j2" type="revolute"><parent link="hub"/><child link="bar"/><axis xyz="0 0 1"/>
    <limit lower="-3.141592653589793" upper="3.141592653589793" effort="1" velocity="1"/></joint>
  <link name="bar"><collision><origin xyz="0.5 0 0"/>
    <geometry><box size="1.0 0.001 0.05"/></geometry></collision></link>
  <link name="far"><collision><origin xyz="0 0 5"/>
    <geometry><sphere radius="0.1"/></geometry></collision></link>
  <joint name="j3" type="fixed"><parent link="bar"/><child link="far"/></joint>
</robot>"""


@pytest.fixture(scope="module")
def arm():
    model = pin.buildModelFromXML(URDF)
    geoms = pin.buildGeomFromUrdfString(model, URDF, pin.GeometryType.COLLISION)
    geoms.addAllCollisionPairs()
    groups = [model.frames[g.parentFrame].name for g in geoms.geometryObjects]
    return model, geoms, groups


def derived(arm, home, **settings):
    model, geoms, groups = arm
    pairs = derive_pairs(model, geoms, groups, np.array(home, float), model.lowerPositionLimit,
                         model.upperPositionLimit, settings=PairSettings(margin=0.0, **settings))  # fmt: skip
    return {frozenset((p.first, p.second)): p.reason for p in pairs}


def test_always_follows_the_hand_computed_fraction(arm):
    """The bar meets the block for |θ| < 60° (cos θ > 0.5): a third of the turn."""
    home = [0.0, np.pi]  # bar pointing away from the block: not in contact at home
    assert (
        derived(arm, home, always_fraction=0.30, samples=3000).get(frozenset(("base", "bar")))
        is Reason.ALWAYS
    )
    assert frozenset(("base", "bar")) not in derived(arm, home, always_fraction=0.36, samples=3000)


def test_default_at_home_adjacent_and_never(arm):
    touching = derived(arm, [0.0, 0.0])
    assert touching[frozenset(("base", "bar"))] is Reason.DEFAULT
    assert touching[frozenset(("base", "hub"))] is Reason.ADJACENT
    assert touching[frozenset(("hub", "bar"))] is Reason.ADJACENT
    assert frozenset(("base", "far")) not in touching  # never in collision: checked unless asked
    skipped = derived(arm, [0.0, 0.0], skip_never=True)
    assert skipped[frozenset(("base", "far"))] is Reason.NEVER and skipped[frozenset(("hub", "far"))]
    assert derived(arm, [0.0, 0.0], seed=3) == derived(arm, [0.0, 0.0], seed=3)


def test_track_forearm_flange_contact_is_reported(capsys):
    """The VS060's forearm and flange hulls touch at its home (coal's own distance, apart from the
    derivation): the pair is left out as Default and said so on stderr."""
    import coal

    from robotsp.cell import load_cell
    from robotsp.paths import data_dir
    from robotsp.robot import _NOTED

    _NOTED.clear()
    robot = load_cell(data_dir() / "cells/airbus_vs060_track.yaml").robot
    assert "J4–J6" in capsys.readouterr().err
    cm = robot.collision_model
    data = robot.model.createData()
    pin.framesForwardKinematics(robot.model, data, robot.home)
    gdata = cm.createData()
    pin.updateGeometryPlacements(robot.model, data, cm, gdata)
    by = {g.name: k for k, g in enumerate(cm.geometryObjects)}
    a, b = by["J4_0"], by["J6_0"]
    req, res = coal.DistanceRequest(), coal.DistanceResult()
    ga, gb = cm.geometryObjects[a].geometry, cm.geometryObjects[b].geometry
    d = coal.distance(ga, gdata.oMg[a], gb, gdata.oMg[b], req, res)
    assert d < 1e-3
    assert any(p.reason is Reason.DEFAULT and {p.first, p.second} == {"J4", "J6"} for p in robot.unchecked)
