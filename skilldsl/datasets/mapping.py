"""Which fields of a dataset are the TCP and the gripper, in which frame and units: a :class:`Mapping`.

A mapping comes from a small YAML file (``skilldsl/schema/mapping.schema.json``, docs/datasets.md), from the
command line (each flag overrides the file), and from the format's defaults, in that order. A field is named as
the source names it, with an optional slice of its components: ``observation.state[0:3]``,
``obs/robot0_eef_quat``, ``/gripper/joint_states.position[0]``. Every setting remembers where it was given, so
a mismatch with the data names both: the dataset file and the line (or flag) of the setting.

A reader gives :class:`Episode` records: the source's fields as (N, k) arrays and the time [s] of every sample;
:meth:`Mapping.trajectory` turns one into a :class:`~skilldsl.demos.Trajectory` in the robot's base frame
(metres, unit xyzw quaternions, gripper opening 0 closed .. 1 open).
"""

from __future__ import annotations

import re
from dataclasses import dataclass, field, replace

import numpy as np

from skilldsl.datasets import ORIENTATION_FORMATS, UNITS
from skilldsl.demos.trajectory import Trajectory
from skilldsl.errors import UserError
from skilldsl.geometry import Pose

SETTINGS = ("position", "orientation", "orientation_format", "gripper", "gripper_range", "units", "frame", "time",
            "fps", "pose_topic", "tf")
_FIELD = re.compile(r"^(?P<name>[^\[\]]+?)(\[(?P<start>-?\d+)?(?P<colon>:)?(?P<stop>-?\d+)?\])?$")
#: a quaternion norm outside this band is not a unit quaternion: a wrong field or orientation format
NORM_BAND = (0.9, 1.1)


@dataclass(frozen=True)
class FieldRef:
    """A source field and the components taken from it (``start:stop``; a single index is ``i:i+1``)."""

    name: str
    start: int | None = None
    stop: int | None = None
    text: str = ""

    @classmethod
    def parse(cls, text: str, origin: str) -> FieldRef:
        match = _FIELD.match(text.strip())
        if not match:
            raise UserError(f"{origin}: {text!r} is not a field (a name, optionally with [i] or [start:stop])")
        start = int(match["start"]) if match["start"] is not None else None
        stop = int(match["stop"]) if match["stop"] is not None else None
        if match["start"] is not None and not match["colon"]:
            stop = start + 1 if start != -1 else None
        return cls(match["name"], start, stop, text.strip())

    def take(self, values: np.ndarray) -> np.ndarray:
        """The components of (N, k) ``values`` this reference takes."""
        return values[:, self.start:self.stop]


@dataclass(frozen=True)
class Episode:
    """One demonstration in a source: its ``name``, the time [s] of each sample, its fields as (N, k) arrays,
    and where it is (``source``: the file, for messages)."""

    name: str
    t: np.ndarray
    fields: dict[str, np.ndarray]
    source: str


@dataclass(frozen=True)
class Mapping:
    """See the module docstring; ``origins`` says where each setting was given (a file:line:col or a flag)."""

    position: FieldRef | None = None
    orientation: FieldRef | None = None
    orientation_format: str = "xyzw"
    gripper: FieldRef | None = None
    gripper_range: tuple[float, float] = (0.0, 1.0)
    units: str = "m"
    frame: Pose = field(default_factory=lambda: Pose(np.zeros(3)))
    time: FieldRef | None = None
    fps: float | None = None
    pose_topic: str | None = None
    tf: tuple[str, str] | None = None
    origins: dict = field(default_factory=dict)

    def origin(self, setting: str) -> str:
        return self.origins.get(setting, "the format's default")

    def with_defaults(self, **defaults) -> Mapping:
        """This mapping with ``defaults`` for the settings it does not give."""
        changes = {k: v for k, v in defaults.items() if k not in self.origins and v is not None}
        return replace(self, **changes, origins={**{k: "the format's default" for k in changes}, **self.origins})

    def trajectory(self, episode: Episode) -> Trajectory:
        """The demonstration ``episode`` holds, in the robot's base frame (located errors on any mismatch)."""
        if self.position is None or self.orientation is None:
            missing = "position" if self.position is None else "orientation"
            raise UserError(f"no {missing} field: give --{missing} FIELD or '{missing}:' in a mapping file "
                            f"(the source's fields: {', '.join(sorted(episode.fields))})", episode.source)
        position = self._components(episode, "position", 3) * UNITS[self.units]
        orientation = self._orientation(episode)
        position = self.frame.rotation.apply(position) + self.frame.position
        from scipy.spatial.transform import Rotation

        orientation = (self.frame.rotation * Rotation.from_quat(orientation)).as_quat()
        gripper = self._gripper(episode)
        t = np.asarray(episode.t, dtype=float)
        backwards = np.nonzero(np.diff(t) <= 0)[0]
        if backwards.size:
            i = int(backwards[0])
            raise UserError(f"episode {episode.name}: time {t[i + 1]:g} s of sample {i + 1} is not after "
                            f"{t[i]:g} s (the time comes from {self.origin('time')})", episode.source)
        return Trajectory(t - t[0], position, orientation, gripper)

    def _components(self, episode: Episode, setting: str, width: int) -> np.ndarray:
        ref: FieldRef = getattr(self, setting)
        if ref.name not in episode.fields:
            raise UserError(f"{setting} {ref.text!r} ({self.origin(setting)}): episode {episode.name} has no field "
                            f"{ref.name!r} (it has: {', '.join(sorted(episode.fields))})", episode.source)
        values = ref.take(np.asarray(episode.fields[ref.name], dtype=float).reshape(len(episode.t), -1))
        if values.shape[1] != width:
            full = np.asarray(episode.fields[ref.name]).reshape(len(episode.t), -1).shape[1]
            raise UserError(f"{setting} {ref.text!r} ({self.origin(setting)}) takes {values.shape[1]} of the "
                            f"{full} components of {ref.name!r}; {setting} needs {width}", episode.source)
        if not np.all(np.isfinite(values)):
            raise UserError(f"{setting} {ref.text!r}: episode {episode.name} has values that are not finite",
                            episode.source)
        return values

    def _orientation(self, episode: Episode) -> np.ndarray:
        from scipy.spatial.transform import Rotation

        if self.orientation_format == "rotvec":
            return Rotation.from_rotvec(self._components(episode, "orientation", 3)).as_quat()
        q = self._components(episode, "orientation", 4)
        if self.orientation_format == "wxyz":
            q = q[:, [1, 2, 3, 0]]
        norms = np.linalg.norm(q, axis=1)
        bad = np.nonzero((norms < NORM_BAND[0]) | (norms > NORM_BAND[1]))[0]
        if bad.size:
            raise UserError(f"orientation {self.orientation.text!r} ({self.origin('orientation')}): sample "
                            f"{bad[0]} of episode {episode.name} has norm {norms[bad[0]]:.3g}, not a unit quaternion "
                            f"(another field, or orientation_format rotvec?)", episode.source)
        return q

    def _gripper(self, episode: Episode) -> np.ndarray:
        if self.gripper is None:
            return np.ones(len(episode.t))
        values = self._components(episode, "gripper", 1)[:, 0]
        closed, opened = self.gripper_range
        opening = (values - closed) / (opened - closed)
        outside = np.nonzero((opening < -0.05) | (opening > 1.05))[0]
        if outside.size:
            raise UserError(f"gripper {self.gripper.text!r}: sample {outside[0]} of episode {episode.name} is "
                            f"{values[outside[0]]:g}, outside the gripper range [{closed:g}, {opened:g}] "
                            f"({self.origin('gripper_range')})", episode.source)
        return np.clip(opening, 0.0, 1.0)


def load_mapping(path=None, flags: dict | None = None) -> Mapping:
    """The mapping of file ``path`` (optional) with the command line's ``flags`` (setting -> (value, flag))."""
    values: dict = {}
    origins: dict = {}
    if path is not None:
        from skilldsl.files.datafile import load_checked

        data, locator = load_checked(path, "mapping", "mapping")
        for key, value in data.items():
            line, column = locator.at((key,))
            values[key], origins[key] = value, f"{path}:{line}:{column}"
    for key, (value, flag) in (flags or {}).items():
        if value is not None:
            values[key], origins[key] = value, flag
    return _build(values, origins)


def _build(values: dict, origins: dict) -> Mapping:
    kwargs = {}
    for key in ("position", "orientation", "gripper", "time"):
        if key in values:
            kwargs[key] = FieldRef.parse(str(values[key]), origins[key])
    if "orientation_format" in values:
        if values["orientation_format"] not in ORIENTATION_FORMATS:
            raise UserError(f"{origins['orientation_format']}: orientation format {values['orientation_format']!r} "
                            f"(known: {', '.join(ORIENTATION_FORMATS)})")
        kwargs["orientation_format"] = values["orientation_format"]
    if "units" in values:
        if values["units"] not in UNITS:
            raise UserError(f"{origins['units']}: units {values['units']!r} (known: {', '.join(UNITS)})")
        kwargs["units"] = values["units"]
    if "gripper_range" in values:
        closed, opened = (float(v) for v in values["gripper_range"])
        if closed == opened:
            raise UserError(f"{origins['gripper_range']}: the closed and open values are the same ({closed:g})")
        kwargs["gripper_range"] = (closed, opened)
    if "frame" in values:
        frame = values["frame"]
        if isinstance(frame, list | tuple):
            if len(frame) != 6:
                raise UserError(f"{origins['frame']}: a frame is x, y, z [m] and roll, pitch, yaw [deg]")
            frame = {"position": frame[:3], "rpy_deg": frame[3:]}
        from skilldsl.files.datafile import pose_from_data

        kwargs["frame"] = pose_from_data(frame)
    if "fps" in values:
        if not float(values["fps"]) > 0:
            raise UserError(f"{origins['fps']}: fps must be positive, not {values['fps']}")
        kwargs["fps"] = float(values["fps"])
    if "pose_topic" in values:
        kwargs["pose_topic"] = str(values["pose_topic"])
    if "tf" in values:
        if len(values["tf"]) != 2:
            raise UserError(f"{origins['tf']}: tf is the parent frame and the TCP's frame")
        kwargs["tf"] = (str(values["tf"][0]), str(values["tf"][1]))
    return Mapping(**kwargs, origins=origins)
