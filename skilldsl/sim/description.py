"""Robot descriptions as data: which URDF, which joints and links do what, and the poses and settings of an
arm in the simulated cell (docs/robots.md; the format is ``skilldsl/schema/robot.schema.json``).

:func:`load_robot` takes a shipped name (``xarm6``, the files of ``skilldsl/robots``) or the path of a robot
file, checks it against the schema and then against its URDF (:mod:`skilldsl.sim.urdf_check`), so that a
robot that cannot work (a missing link, a TCP outside the arm's chain, a camera that sees no table) is
refused with a located error before anything moves.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from functools import cache
from pathlib import Path

import numpy as np

from skilldsl.errors import UserError
from skilldsl.files.datafile import Locator, load_checked, pose_from_data
from skilldsl.geometry import Pose

ROBOTS_DIR = Path(__file__).resolve().parents[1] / "robots"
DEFAULT_ARM = "xarm6"


@dataclass(frozen=True)
class JointLimits:
    """Per arm joint overrides of the URDF's limits (None: the URDF's)."""

    lower: tuple[float, ...] | None = None
    upper: tuple[float, ...] | None = None
    velocity: tuple[float, ...] | None = None
    effort: tuple[float, ...] | None = None


@dataclass(frozen=True)
class TaskParameterDefault:
    """A robot file's value for a task parameter (``task_parameters``), as ``--param`` writes it, and where
    the file gives it (for errors: the value may not suit a task's parameter)."""

    name: str
    value: str
    line: int | None = None
    column: int | None = None


@dataclass(frozen=True, eq=False)
class RobotDescription:
    """An arm, its gripper, wrist camera and F/T sensor; see the robot file format in docs/robots.md."""

    name: str
    urdf: str                      # a pybullet_data path or an absolute file path
    base: Pose
    arm_joints: tuple[str, ...]
    home_q: np.ndarray
    observation_q: np.ndarray
    rest_q: np.ndarray             # the IK's null-space rest pose
    tcp_link: str
    tcp_offset: Pose
    gripper_joints: tuple[str, ...]
    finger_links: tuple[str, str]
    gripper_open: float
    gripper_closed: float
    gripper_max_gap: float
    ft_joint: str
    camera_mount: Pose
    effort_margin: float = 2.0
    limits: JointLimits = JointLimits()
    gripper_force: float = 1.0
    gripper_speed: float | None = None   # None: the URDF's
    finger_friction: float = 1.2
    camera_width: int = 640
    camera_height: int = 480
    camera_fov_deg: float = 42.0
    torque_point: Pose | None = None   # where the F/T torques are taken about, in the TCP frame (None: the flange)
    postures: dict = field(default_factory=dict)   # name -> joint angles (arm.postures)
    task_parameters: tuple[TaskParameterDefault, ...] = ()   # this robot's defaults of task parameters
    source: str | None = None      # the robot file

    @property
    def dof(self) -> int:
        return len(self.arm_joints)

    def posture(self, name: str) -> np.ndarray | None:
        """The joint angles the robot file names ``name`` under ``arm.postures`` (a cell's start), or None."""
        return self.postures.get(name)

    def gripper_q(self, opening: float) -> float:
        """Gripper joint value for an opening in [0, 1] (1 = open)."""
        opening = min(max(float(opening), 0.0), 1.0)      # np.clip's value, without its per-call cost
        return self.gripper_closed + opening * (self.gripper_open - self.gripper_closed)

    def gripper_opening(self, q: float) -> float:
        """Opening in [0, 1] for a gripper joint value."""
        return min(max(float((q - self.gripper_closed) / (self.gripper_open - self.gripper_closed)), 0.0), 1.0)

    def gripper_gap(self, q: float) -> float:
        """Metres between the finger pads for a gripper joint value (linear between closed and open; not
        clipped, so that differences of gaps are differences of joint values)."""
        return self.gripper_max_gap * (q - self.gripper_closed) / (self.gripper_open - self.gripper_closed)

    def gripper_travel(self, metres: float) -> float:
        """The size in joint units of a change of ``metres`` in the gap (>= 0 for ``metres`` >= 0)."""
        return metres * abs(self.gripper_open - self.gripper_closed) / self.gripper_max_gap

    def gripper_range(self) -> tuple[float, float]:
        """(low, high) of the gripper joint values, whichever of open and closed is the higher."""
        return min(self.gripper_open, self.gripper_closed), max(self.gripper_open, self.gripper_closed)


def _point(values) -> Pose | None:
    return None if values is None else Pose([float(v) for v in values])


def _number(value) -> float | None:
    return None if value is None else float(value)


def _tuple(values) -> tuple[float, ...] | None:
    return None if values is None else tuple(float(v) for v in values)


def _task_parameters(data: dict, locator: Locator | None) -> tuple[TaskParameterDefault, ...]:
    """The file's ``task_parameters``, each value as ``--param`` text (``true``/``false`` for booleans)."""
    defaults = []
    for name, value in (data.get("task_parameters") or {}).items():
        text = str(value).lower() if isinstance(value, bool) else str(value)
        line, column = locator.at(("task_parameters", name)) if locator is not None else (None, None)
        defaults.append(TaskParameterDefault(name, text, line, column))
    return tuple(defaults)


def description_from_data(data: dict, folder: Path | None = None, source: str | None = None,
                          locator: Locator | None = None) -> RobotDescription:
    """The description of a robot file's (schema-valid) data; ``urdf`` resolved against ``folder`` first."""
    arm, tcp, gripper, camera = data["arm"], data["tcp"], data["gripper"], data["camera"]
    urdf = data["urdf"]
    if folder is not None and (folder / urdf).is_file():
        urdf = str((folder / urdf).resolve())
    limits = arm.get("limits") or {}
    home = np.asarray(arm["home_q"], dtype=float)
    postures = {name: np.asarray(q, dtype=float) for name, q in (arm.get("postures") or {}).items()}
    return RobotDescription(
        name=data["name"], urdf=urdf, base=pose_from_data(data.get("base")), arm_joints=tuple(arm["joints"]),
        home_q=home, observation_q=np.asarray(arm.get("observation_q", home), dtype=float),
        rest_q=np.asarray(arm.get("rest_q", home), dtype=float), postures=postures,
        tcp_link=tcp["link"], tcp_offset=pose_from_data(tcp["offset"]),
        gripper_joints=tuple(gripper["joints"]), finger_links=tuple(gripper["finger_links"]),
        gripper_open=float(gripper["open"]), gripper_closed=float(gripper["closed"]),
        gripper_max_gap=float(gripper["max_gap_m"]), ft_joint=data["ft_sensor"]["joint"],
        camera_mount=pose_from_data(camera["mount"]), effort_margin=float(arm.get("effort_margin", 2.0)),
        limits=JointLimits(*(_tuple(limits.get(k)) for k in ("lower", "upper", "velocity", "effort"))),
        gripper_force=float(gripper.get("force", 1.0)), gripper_speed=_number(gripper.get("speed")),
        finger_friction=float(gripper.get("finger_friction", 1.2)),
        camera_width=int(camera.get("width", 640)), camera_height=int(camera.get("height", 480)),
        camera_fov_deg=float(camera.get("fov_deg", 42.0)), source=source,
        task_parameters=_task_parameters(data, locator),
        torque_point=_point(data["ft_sensor"].get("torque_point")))


#: the largest URDF whose mesh files :func:`files_read` looks for [bytes]
MAX_URDF_BYTES = 20_000_000


def files_read(path: str | Path) -> set[Path]:
    """The files the robot file ``path`` reads besides itself: its URDF when the file is beside it (a
    pybullet_data URDF is on every machine) and the mesh files the URDF names by relative path. An empty
    set for a file that is no robot file; what a campaign's workers on other machines need
    (:class:`skilldsl.evaluation.bundle.FileBundle`)."""
    from skilldsl.files.inputs import load_yaml_file

    path = Path(path)
    try:
        data = load_yaml_file(path) if path.suffix in (".yaml", ".yml") else None
    except (OSError, UnicodeDecodeError, ValueError):
        return set()
    if not isinstance(data, dict) or not {"urdf", "arm", "tcp"} <= data.keys():
        return set()
    urdf = path.parent / str(data["urdf"])
    return {urdf.resolve(), *_meshes(urdf)} if urdf.is_file() else set()


def _meshes(urdf: Path) -> set[Path]:
    """The existing files a URDF names by a relative ``filename`` (meshes), found as PyBullet finds them:
    beside the URDF, ``package://`` stripped (also from the folder above, a ROS package's layout)."""
    import xml.etree.ElementTree as ElementTree

    from skilldsl.files.inputs import read_regular_file

    try:
        root = ElementTree.fromstring(read_regular_file(urdf, MAX_URDF_BYTES))
    except (OSError, ElementTree.ParseError):
        return set()
    found = set()
    for name in {element.get("filename") for element in root.iter() if element.get("filename")}:
        packaged = name.startswith("package://")
        name = name.removeprefix("package://")
        if "://" in name or Path(name).is_absolute():
            continue
        folders = (urdf.parent, urdf.parent.parent) if packaged else (urdf.parent,)
        found |= {(folder / name).resolve() for folder in folders if (folder / name).is_file()}
    return found


def shipped_arms() -> list[str]:
    """Names of the robot files shipped in ``skilldsl/robots``."""
    return sorted(p.stem for p in ROBOTS_DIR.glob("*.yaml"))


def load_robot(arm: str | Path | RobotDescription | None = None) -> RobotDescription:
    """The description of ``arm``: a shipped name (default ``xarm6``), a robot file, or a description."""
    if isinstance(arm, RobotDescription):
        return arm
    text = str(arm or DEFAULT_ARM)
    if text in shipped_arms():
        return _load_file(str(ROBOTS_DIR / f"{text}.yaml"), None, False)
    if not Path(text).is_file():
        raise UserError(f"unknown arm {text!r}: not a robot file nor a shipped arm ({', '.join(shipped_arms())})")
    resolved = Path(text).resolve()
    if resolved.parent == ROBOTS_DIR:
        return load_robot(resolved.stem)
    return _load_file(str(resolved), None if str(resolved) == text else text, True)


@cache
def _load_file(path: str, shown: str | None, checked: bool) -> RobotDescription:
    """The description in the file ``path``, checked against the schema and the URDF unless it is shipped
    (``checked=False``: the tests check those, :func:`check_robot_file`); errors name it as ``shown``."""
    data, locator = load_checked(shown or path, "robot", "robot", checked)
    if checked:
        _check_lengths(data, locator)
    description = description_from_data(data, Path(path).parent, path, locator)
    if checked:
        from skilldsl.sim.urdf_check import check_robot

        check_robot(description, locator)
    return description


def check_robot_file(path) -> RobotDescription:
    """Every check of a robot file, uncached (``skilldsl check``; the tests run it on the shipped ones); errors
    name the file as ``path`` is written."""
    return _load_file.__wrapped__(str(Path(path).resolve()), str(path), True)


def _check_lengths(data: dict, locator: Locator) -> None:
    """Every per-joint list has one value per arm joint; the gripper's open and closed values differ."""
    arm = data["arm"]
    n = len(arm["joints"])
    per_joint = [(("arm", key), arm.get(key)) for key in ("home_q", "observation_q", "rest_q")]
    per_joint += [(("arm", "limits", k), v) for k, v in (arm.get("limits") or {}).items()]
    per_joint += [(("arm", "postures", k), v) for k, v in (arm.get("postures") or {}).items()]
    for where, values in per_joint:
        if values is not None and len(values) != n:
            raise locator.error(where, f"{len(values)} values for {n} arm joints")
    if data["gripper"]["closed"] == data["gripper"]["open"]:
        raise locator.error(("gripper", "closed"), "closed must differ from open: the gripper would not move")
