"""The registered arms as data: where each description's files are, its frames, limits, home and tool.

A ``RobotDescription`` is a frozen record; ``ROBOTS`` lists every registered one explicitly and a test
walks it. ``robotsp.robot.load_robot`` turns a description (registered, or one of a user's URDF) into a
ready ``Robot``."""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field, replace
from enum import Enum
from pathlib import Path

import numpy as np

from . import paper_cell
from .collision_pairs import PairSettings
from .end_effectors import Tool, side_drill
from .errors import InputError
from .paths import data_dir, example_robot_data_share
from .registry import Registry
from .validate import number

#: The paper's experimental joint limits (its Denso VS060 runs), the default for every 6-DoF arm.
PAPER_VELOCITY = paper_cell.VELOCITY  # rad/s
PAPER_ACCELERATION = paper_cell.ACCELERATION  # rad/s²
#: m: the step of a linear track's positions tried for each target (its IK runs at each); ``track_step``
#: of a description or a cell's robot overrides it
DEFAULT_TRACK_STEP = 0.25
#: m/s²: a linear track's acceleration limit when none is given (a URDF gives velocities only)
TRACK_ACCELERATION = 1.0


class Source(Enum):
    """Which folder a description's relative paths start from."""

    EXAMPLE_ROBOT_DATA = "example-robot-data"  # the installed wheel's share/ folder
    ROBOTSP_DATA = "robotsp-data"  # robotsp's own data folder (vendored descriptions)
    FILES = "files"  # paths as given (a user's URDF)

    def root(self) -> Path:
        if self is Source.EXAMPLE_ROBOT_DATA:
            return example_robot_data_share()
        if self is Source.ROBOTSP_DATA:
            return data_dir()
        return Path()


@dataclass(frozen=True)
class RobotDescription:
    """An arm as data: URDF (and SRDF) relative to ``source``'s folder; ``packages`` maps ``package://``
    prefixes to folders (relative to the same root) and ``package_roots`` are searched for the others;
    the base frame the arm stands on and the flange frame tools mount on; limits, home and default tool.

    ``removed_joints`` are dropped from the model (a gripper's fingers), ``removed_geometries`` are name
    prefixes of collision geometries that are not bodies or that the tool replaces; ``disabled_pairs``
    are link pairs never checked beyond the SRDF's; ``standing_links`` touch the floor by design;
    ``convex`` replaces mesh collision geometry by its convex hulls (fast, conservative); a 7-DoF arm
    names its ``locked_joint`` (a configuration index) which is discretised like the free DoF; a linear
    track (one prismatic joint before the arm) is discretised every ``track_step`` metres; ``revolute``
    makes continuous joints revolute within ±2π (analytic IK needs one coordinate per joint); without an SRDF
    the pairs left unchecked are derived with ``pair_settings``."""

    name: str
    urdf: str
    source: Source
    base_frame: str
    flange: str
    home: tuple[float, ...]
    tool: Tool | Callable[[], Tool]  # a callable builds it when first asked for (``default_tool``)
    srdf: str | None = None
    packages: tuple[tuple[str, str], ...] = ()
    package_roots: tuple[str, ...] = ()
    velocity: tuple[float, ...] = PAPER_VELOCITY
    acceleration: tuple[float, ...] = PAPER_ACCELERATION
    removed_joints: tuple[str, ...] = ()
    removed_geometries: tuple[str, ...] = ()
    disabled_pairs: tuple[tuple[str, str], ...] = ()
    standing_links: tuple[str, ...] = ()
    convex: bool = False
    locked_joint: int | None = None
    track_step: float = DEFAULT_TRACK_STEP
    revolute: bool = False
    pair_settings: PairSettings = PairSettings()
    summary: str = field(default="", compare=False)
    display_name: str = field(default="", compare=False)

    @property
    def urdf_path(self) -> Path:
        """The URDF (with ``revolute``, its cached copy whose continuous joints are revolute within ±2π)."""
        path = self.source.root() / self.urdf
        if not self.revolute:
            return path
        from .urdf import revolute_copy

        return revolute_copy(path, self.package_dirs)

    @property
    def srdf_path(self) -> Path | None:
        return None if self.srdf is None else self.source.root() / self.srdf

    @property
    def default_tool(self) -> Tool:
        """The tool the arm carries unless told otherwise."""
        return self.tool if isinstance(self.tool, Tool) else self.tool()

    @property
    def package_map(self) -> dict[str, Path]:
        """``package://`` prefix -> folder."""
        return {prefix: self.source.root() / folder for prefix, folder in self.packages}

    def load(self, geometry=None):
        """Pinocchio (model, collision geometry model) of the URDF as it is (nothing removed or added);
        ``geometry`` a ``pin.GeometryType``, None for the model alone."""
        import pinocchio as pin

        from .urdf import load_urdf

        gtype = pin.GeometryType.COLLISION if geometry is None else geometry
        return load_urdf(
            self.urdf_path,
            packages=self.package_map,
            package_dirs=self.package_dirs,
            geometry=gtype,
            name=self.name,
        )

    @property
    def package_dirs(self) -> list[str]:
        """Folders the URDF's other ``package://`` URIs resolve against."""
        return [str(self.source.root() / d) for d in self.package_roots] + [str(self.source.root())]


_UR = "example-robot-data/robots/ur_description"
_UR_HOME = (0.0, -1.9, 1.9, -1.57, -1.57, 0.0)
# Link pairs that never need checking on a UR arm (adjacent or always apart), beyond what an SRDF lists.
_UR_DISABLED = (
    ("base_link", "shoulder_link"), ("base_link", "upper_arm_link"), ("shoulder_link", "upper_arm_link"),
    ("upper_arm_link", "forearm_link"), ("forearm_link", "wrist_1_link"), ("forearm_link", "wrist_2_link"),
    ("wrist_1_link", "wrist_2_link"), ("wrist_1_link", "wrist_3_link"), ("wrist_2_link", "wrist_3_link"),
)  # fmt: skip


def _ur(name: str, srdf: str | None = None) -> RobotDescription:
    return RobotDescription(
        name=name,
        urdf=f"{_UR}/urdf/{name}_joint_limited_robot.urdf",
        srdf=srdf and f"{_UR}/srdf/{srdf}",
        source=Source.EXAMPLE_ROBOT_DATA,
        base_frame="base_link",
        flange="tool0",
        home=_UR_HOME,
        tool=side_drill(),
        disabled_pairs=_UR_DISABLED,
        removed_geometries=("ee_link",),
        standing_links=("base_link", "shoulder_link"),
        summary=f"Universal Robots {name.upper()} (example-robot-data, joints ±π), side-mounted drill",
        display_name=name.upper(),
    )


DENSO_VS060 = RobotDescription(
    name="denso_vs060",
    urdf="robots/denso_vs060/vs060.urdf",
    srdf="robots/denso_vs060/vs060.srdf",
    source=Source.ROBOTSP_DATA,
    packages=(("denso_robot_descriptions/vs060_description", "robots/denso_vs060"),),
    base_frame="base_link",
    flange="J6",
    home=tuple(np.radians(paper_cell.HOME_DEG)),
    tool=paper_cell.makita_drill,  # built from the paper's files when first used
    # the forearm's hull (a fork's) touches the flange for |q5| > 100°; their meshes stay >= 8 mm apart
    # over the whole q5 range and every q6 (tests/test_collision_geometry.py)
    disabled_pairs=(("J4", "J6"),),
    standing_links=("base_link", "J1"),
    convex=True,
    summary="Denso VS060 (DENSO WAVE's description, vendored; the paper's arm), the paper's Makita drill",
    display_name="Denso VS060",
)

DENSO_VS060_OPENRAVE = replace(
    DENSO_VS060,
    name="denso_vs060_openrave",
    urdf="robots/denso_vs060_openrave/vs060_openrave.urdf",
    convex=False,
    disabled_pairs=(),  # the hulls' J4–J6 contact is no concern of the meshes, which OpenRAVE checked
    summary="Denso VS060 as the paper checked it: DENSO's URDF with the link meshes of the authors' "
    "OpenRAVE model, exact (converted by tools/convert_paper_cell.py); the paper's Makita drill",
    display_name="Denso VS060 (OpenRAVE)",
)

PANDA = RobotDescription(
    name="panda",
    urdf="example-robot-data/robots/panda_description/urdf/panda.urdf",
    srdf="example-robot-data/robots/panda_description/srdf/panda.srdf",
    source=Source.EXAMPLE_ROBOT_DATA,
    base_frame="panda_link0",
    flange="panda_link8",
    home=(0.0, -1.109, 0.0, -2.74, 0.0, 1.63, 0.0),
    tool=side_drill(),
    removed_joints=("panda_finger_joint1", "panda_finger_joint2"),
    removed_geometries=("panda_hand", "panda_leftfinger", "panda_rightfinger"),
    velocity=(2.175, 2.175, 2.175, 2.175, 2.61, 2.61, 2.61),
    acceleration=(15.0, 7.5, 10.0, 12.5, 15.0, 20.0, 20.0),
    standing_links=("panda_link0", "panda_link1"),
    convex=True,
    locked_joint=6,
    summary="Franka Emika Panda (7-DoF, example-robot-data, hand removed; joint 7 discretised), side drill",
    display_name="Franka Panda",
)

KINOVA = RobotDescription(
    name="kinova",
    urdf="example-robot-data/robots/kinova_description/robots/kinova.urdf",
    source=Source.EXAMPLE_ROBOT_DATA,
    base_frame="base",
    flange="j2s6s200_end_effector",
    home=(),
    tool=side_drill(),
    revolute=True,
    convex=True,
    # its SRDF lists no pairs: they are derived from the URDF (robotsp.collision_pairs)
    summary="Kinova Jaco 2 j2s6s200 (example-robot-data; continuous joints within ±2π, pairs derived), "
    "side drill",
    display_name="Kinova Jaco 2",
)

#: the paper's arm as the paper checked it (the default cell's): the notebooks' and the command line's default
DEFAULT_ROBOT = "denso_vs060_openrave"

ROBOTS: Registry[RobotDescription] = Registry("robot", [
    _ur("ur3"),
    _ur("ur5", "ur5_joint_limited_robot.srdf"),
    _ur("ur10"),
    DENSO_VS060,
    DENSO_VS060_OPENRAVE,
    PANDA,
    KINOVA,
])  # fmt: skip


def urdf_description(
    urdf,
    flange: str,
    *,
    srdf=None,
    package_dirs=(),
    base_frame: str = "",
    home=None,
    velocity=None,
    acceleration=None,
    tool: Tool | None = None,
    name: str | None = None,
    xacro_args: dict | None = None,
    track_step: float = DEFAULT_TRACK_STEP,
) -> RobotDescription:
    """A description of a user's arm from its URDF file (paths as given; a ``.xacro`` file expanded with
    ``xacro_args``). ``base_frame`` defaults to the URDF's root link, ``home`` to the middle of the joint
    ranges, the limits to the paper's (a track's velocity to its URDF's, acceleration TRACK_ACCELERATION);
    package folders found above the URDF are recorded, so every reader resolves the same meshes."""
    from .urdf import expand_xacro, found_packages, is_xacro, revolute_copy

    source = Path(urdf)
    path = expand_xacro(source, xacro_args, package_dirs) if is_xacro(source) else source
    if xacro_args and not is_xacro(source):
        raise InputError(f"robot {source}: xacro arguments given for a file that is not a .xacro")
    packages, removed = (), ()
    if path.is_file():
        path = revolute_copy(path, package_dirs)
        xml = path.read_text(errors="replace")
        packages = tuple((k, str(v)) for k, v in found_packages(xml, path, (), package_dirs).items())
        removed = _off_chain(xml, flange)
    label = name or source.name.split(".")[0]
    return RobotDescription(
        name=label, urdf=str(path), source=Source.FILES, base_frame=base_frame, flange=flange,
        home=() if home is None else tuple(float(v) for v in np.ravel(home)), tool=tool or side_drill(),
        srdf=None if srdf is None else str(srdf), packages=packages, removed_joints=removed,
        package_roots=tuple(str(d) for d in package_dirs),
        velocity=() if velocity is None else tuple(velocity),
        acceleration=() if acceleration is None else tuple(acceleration), convex=True,
        track_step=number(track_step, f"robot {label}: track_step (m)", low=0.0, low_open=True),
        summary=f"{source.name} (a user's URDF)",
        display_name=label,
    )  # fmt: skip


def _off_chain(xml: str, flange: str) -> tuple[str, ...]:
    """The movable joints of a URDF that do not move ``flange`` (a gripper's fingers): held at their neutral
    position, so the arm is the chain from its base to the flange."""
    import pinocchio as pin

    from .urdf import captured_stderr

    try:
        with captured_stderr():  # a faulty URDF is reported, in one line, when the robot is loaded
            model = pin.buildModelFromXML(xml)
    except (ValueError, RuntimeError):
        return ()
    if not model.existFrame(flange):
        return ()
    chain = set(model.supports[model.frames[model.getFrameId(flange)].parentJoint])
    return tuple(model.names[j] for j in range(1, model.njoints) if j not in chain)
