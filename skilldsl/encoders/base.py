"""The encoder protocol, its registry and the model file format.

An encoder learns a skill from demonstrations and generates trajectories for new start and goal poses::

    enc = make_encoder("dmp", n_basis=50).fit(demos)
    traj = enc.generate(start, goal, dt=0.02)
    enc.save("skills/pick/models/dmp.npz")
    same = load_encoder("skills/pick/models/dmp.npz")

Subclasses follow scikit-learn conventions: the constructor takes hyperparameters only (keyword arguments
stored under the same names), ``fit`` returns self, learned state ends in ``_``. What they accept is their
``spec`` (:mod:`skilldsl.encoders.params`: the built-ins' table, else derived from the class). They implement
``_fit(states, demos)``, ``_generate(start, goal, duration, dt, **params) -> Rollout`` and list the
learned arrays in ``_learned``. Everything works in the 6-D state [x, y, z, rx, ry, rz] with rotation vectors
relative to ``reference_quaternion_`` (the mean demonstrated orientation).
"""

from __future__ import annotations

import importlib
import inspect
from dataclasses import dataclass
from typing import ClassVar

import numpy as np
from threadpoolctl import threadpool_limits  # a dependency of scikit-learn

from skilldsl.demos import DEFAULT_DT, Trajectory, from_state, mean_quaternion, preprocess, to_state
from skilldsl.encoders.params import (
    EncoderSpec,
    add_spec,
    builtin_spec,
    encoder_names,
    encoder_spec,
    known_encoder,
    plugin_encoders,
)
from skilldsl.errors import ModelError, UserError
from skilldsl.estimator import Estimator, NotFittedError, parameter_constraints  # noqa: F401 - NotFittedError: skilldsl.encoders exports it
from skilldsl.files.archive import read_archive, write_archive
from skilldsl.files.limits import MAX_DURATION, MAX_SAMPLES, check_sampling
from skilldsl.geometry import Pose
from skilldsl.hyperparameters import Param

#: a demonstration must last at least this many steps of the encoder's dt to be learned from
MIN_RESAMPLED_STEPS = 5
#: sampling period of the test motion that checks a loaded model [s]
PROBE_DT = 0.05
FORMAT = "skilldsl-encoder"
FORMAT_VERSION = 1
GRIPPER_PROFILE_SAMPLES = 101
_REGISTRY: dict[str, type[Encoder]] = {}


@dataclass
class Rollout:
    """What an encoder's ``_generate`` returns: times [s], 6-D states, the phase in [0, 1] of each sample
    (drives the gripper profile) and an optional per-sample (M, 6) variance."""

    t: np.ndarray
    state: np.ndarray
    phase: np.ndarray
    variance: np.ndarray | None = None


class Encoder(Estimator):
    """Base class of motion encoders (a scikit-learn estimator: ``get_params``, ``set_params``, ``clone``)."""

    name: ClassVar[str] = ""
    #: what the encoder accepts (set for each subclass: its entry in the built-in table, else derived)
    spec: ClassVar[EncoderSpec]
    #: per-call parameters ``generate`` accepts besides start, goal, duration and dt (from ``spec``; a
    #: user's encoder without a spec declares them here)
    generate_params: ClassVar[frozenset[str]] = frozenset()
    #: names of learned attributes (ending in ``_``) saved in model files, besides the shared ones
    _learned: ClassVar[tuple[str, ...]] = ()
    _shared_learned: ClassVar[tuple[str, ...]] = ("reference_quaternion_", "gripper_profile_", "mean_duration_")

    def __init_subclass__(cls, **kwargs):
        super().__init_subclass__(**kwargs)
        builtin = builtin_spec(cls.name)
        cls.spec = builtin if builtin is not None and builtin.module == cls.__module__ else _derived_spec(cls)
        cls.generate_params = frozenset(param.name for param in cls.spec.call_params)
        cls._params = cls.spec.hyperparameters
        cls._parameter_constraints = parameter_constraints(cls._params)

    # hyperparameters shared by all encoders; subclasses repeat them in their own signature
    def __init__(self, dt: float = DEFAULT_DT, smoothing_s: float = 0.0):
        self.dt = dt
        self.smoothing_s = smoothing_s

    # --- parameters -----------------------------------------------------------------------------------------
    _kind = "encoder"
    _fitted_attribute = "reference_quaternion_"

    @classmethod
    def _param_names(cls) -> list[str]:
        """Hyperparameter names, in constructor order."""
        return cls.spec.hyperparameter_names()

    def _owner(self) -> str:
        return self.name

    def _unknown_parameter(self, name: str, names: list[str]) -> Exception:
        return UserError(f"encoder {self.name!r} has no hyperparameter {name!r} (has: {', '.join(names)})")

    def check_hyperparameters(self) -> None:
        """Raise UserError for a hyperparameter value that :meth:`fit` would refuse (type, range, choice),
        without data: sizes that would allocate gigabytes are refused before fitting."""
        self.check_params()

    # --- fitting ------------------------------------------------------------------------------------------
    def fit(self, demos: list[Trajectory]) -> Encoder:
        """Learn the skill from demonstrations (raw Trajectories; the shared preprocessing runs here)."""
        if not demos:
            raise UserError(f"encoder {self.name!r}: fit needs at least one demonstration")
        self.check_params()
        for index, demo in enumerate(demos):
            if not demo.duration / self.dt >= MIN_RESAMPLED_STEPS:
                raise UserError(f"encoder {self.name!r}: demonstration {index + 1} lasts {demo.duration:g} s, "
                                f"less than {MIN_RESAMPLED_STEPS} steps of dt = {self.dt:g} s: nothing to learn")
            if demo.duration / self.dt > MAX_SAMPLES:
                raise UserError(f"encoder {self.name!r}: demonstration {index + 1} lasts {demo.duration:g} s, "
                                f"more than {MAX_SAMPLES} steps of dt = {self.dt:g} s")
        # one BLAS thread: a threaded reduction sums in another order, and a model whose last bits depend on
        # the thread count it was trained with makes the runs that use it depend on it too (the arrays here
        # are small: threads gain nothing)
        with threadpool_limits(limits=1):
            processed = [preprocess(d, self.dt, self.smoothing_s) for d in demos]
            self.reference_quaternion_ = mean_quaternion(np.vstack([d.quaternion for d in processed]))
            self.gripper_profile_ = mean_gripper_profile(processed)
            self.mean_duration_ = float(np.mean([d.duration for d in processed]))
            states = [to_state(d, self.reference_quaternion_) for d in processed]
            self._fit(states, processed)
        return self

    def _fit(self, states: list[np.ndarray], demos: list[Trajectory]) -> None:
        raise NotImplementedError

    # --- generation ---------------------------------------------------------------------------------------
    def generate(self, start: Pose, goal: Pose, duration: float | None = None, dt: float = DEFAULT_DT,
                 **skill_params) -> Trajectory:
        """Trajectory from ``start`` to ``goal`` sampled every ``dt`` [s].

        ``duration`` [s] defaults to the mean demonstrated duration; ``skill_params`` are the encoder's
        per-call parameters (``generate_params``).
        """
        self._check_fitted()
        unknown = set(skill_params) - self.generate_params
        if unknown:
            accepted = ", ".join(sorted(self.generate_params)) or "none"
            raise UserError(f"encoder {self.name!r} does not take {', '.join(sorted(unknown))} (accepts: {accepted})")
        try:
            check_sampling(duration, dt)
        except ValueError as error:
            raise UserError(str(error)) from None
        ref = self.reference_quaternion_
        rollout = self._generate(start.as_vector(ref), goal.as_vector(ref), duration, dt, **skill_params)
        gripper = np.interp(rollout.phase, np.linspace(0, 1, GRIPPER_PROFILE_SAMPLES), self.gripper_profile_)
        return from_state(rollout.t, rollout.state, gripper, ref, rollout.variance)

    def _generate(self, start: np.ndarray, goal: np.ndarray, duration: float | None, dt: float,
                  **params) -> Rollout:
        raise NotImplementedError

    def _check_fitted(self) -> None:
        self.check_fitted(f"this {type(self).__name__} is not fitted yet: call fit(demos) first")

    # --- persistence --------------------------------------------------------------------------------------
    def _learned_state(self) -> dict[str, np.ndarray]:
        """Learned arrays to save; override to add e.g. network weights."""
        return {name: np.asarray(getattr(self, name)) for name in self._shared_learned + self._learned}

    def _restore_learned_state(self, arrays: dict[str, np.ndarray]) -> None:
        for name in self._shared_learned + self._learned:
            value = arrays[name]
            setattr(self, name, value.item() if value.ndim == 0 else value)

    def save(self, path) -> None:
        """Write the fitted model to ``path`` (a zip of .npy arrays plus a JSON header; no pickle)."""
        self._check_fitted()
        meta = {"format": FORMAT, "format_version": FORMAT_VERSION, "encoder": self.name,
                "params": _jsonable({name: getattr(self, name) for name in self._param_names()})}
        write_archive(path, meta, self._learned_state())


def mean_gripper_profile(demos: list[Trajectory], samples: int = GRIPPER_PROFILE_SAMPLES) -> np.ndarray:
    """Mean demonstrated gripper opening at ``samples`` equally spaced phases."""
    grid = np.linspace(0.0, 1.0, samples)
    return np.mean([np.interp(grid, d.phase(), d.gripper) for d in demos], axis=0)


def register_encoder(cls: type[Encoder]) -> type[Encoder]:
    """Class decorator adding an encoder to the registry under ``cls.name`` (users may register their own)."""
    if not cls.name:
        raise ValueError(f"{cls.__name__} needs a non-empty class attribute 'name'")
    _REGISTRY[cls.name] = cls
    add_spec(cls.spec)
    return cls


def available_encoders() -> list[str]:
    """The built-in and registered encoders, then the plugins' (:mod:`skilldsl.plugins`, loaded now)."""
    return encoder_names()


def encoder_class(name: str) -> type[Encoder]:
    """Encoder ``name``: built in (its module imported on first use), registered, or a plugin's (the plugins
    are loaded only to find one)."""
    spec = encoder_spec(name)
    if name not in _REGISTRY and spec.module:
        importlib.import_module(spec.module)
    return _REGISTRY.get(name) or plugin_encoders()[name]


def _derived_spec(cls: type[Encoder]) -> EncoderSpec:
    """The spec of an encoder outside the built-in table: its constructor's keyword parameters, typed by their
    annotations (``int | str``, ``float | None``, ...) or else their defaults, and its ``generate_params``."""
    signature = inspect.signature(cls.__init__).parameters.values()
    hyper = tuple(Param(p.name, _annotated_kinds(p), None if p.default is p.empty else p.default)
                  for p in signature if p.name != "self" and p.kind in (p.POSITIONAL_OR_KEYWORD, p.KEYWORD_ONLY))
    calls = tuple(Param(name, _ANY) for name in sorted(cls.generate_params))
    return EncoderSpec(cls.name, hyper, calls)


_ANY = ("bool", "int", "float", "str", "list", "None")


def _annotated_kinds(parameter: inspect.Parameter) -> tuple[str, ...]:
    annotation = parameter.annotation
    if isinstance(annotation, str) and annotation:
        kinds = tuple("list" if part.strip() == "tuple" else part.strip() for part in annotation.split("|"))
        return kinds if all(kind in _ANY for kind in kinds) else _ANY
    if isinstance(annotation, type) and annotation.__name__ in _ANY:
        return (annotation.__name__,)
    default = parameter.default
    name = "list" if isinstance(default, tuple) else type(default).__name__
    return (name,) if default is not parameter.empty and default is not None and name in _ANY else _ANY


def make_encoder(name: str, **hyperparameters) -> Encoder:
    """A new, unfitted encoder ``name`` with ``hyperparameters`` (unknown names are an error)."""
    cls = encoder_class(name)
    valid = cls._param_names()
    unknown = [k for k in hyperparameters if k not in valid]
    if unknown:
        raise UserError(f"encoder {name!r} has no hyperparameter {', '.join(map(repr, unknown))} "
                        f"(has: {', '.join(valid)})")
    return cls(**hyperparameters)


def load_encoder(path, expected: str | None = None) -> Encoder:
    """Read a model written by :meth:`Encoder.save`; a corrupted, foreign or inconsistent file raises
    :class:`ModelError` naming it. ``expected``: the encoder the caller asked for (another one is an error).

    Beyond the format, the file is checked to hold what its encoder needs: known hyperparameters of the
    right types, finite arrays, a unit reference quaternion, and a test motion that generates.
    """
    meta, arrays = read_archive(path, FORMAT, FORMAT_VERSION)
    name = meta.get("encoder")
    if not isinstance(name, str) or not known_encoder(name):
        raise ModelError(f"model was written by unknown encoder {name!r}", str(path))
    if expected is not None and name != expected:
        raise ModelError(f"model is of encoder {name!r}, not {expected!r}", str(path))
    params = meta.get("params", {})
    if not isinstance(params, dict):
        raise ModelError("model file is inconsistent (params is not a mapping)", str(path))
    for key, array in arrays.items():
        if not np.all(np.isfinite(array)):
            raise ModelError(f"model file is inconsistent (array {key} holds non-finite values)", str(path))
    try:
        encoder = make_encoder(name, **params)
        encoder.check_params()
        encoder._restore_learned_state(arrays)
        _check_restored(encoder)
    except KeyError as exc:
        reason = f"member {exc.args[0]}.npy missing"
        raise ModelError(f"model file is incomplete ({reason})", str(path), reason) from None
    except (ValueError, TypeError, IndexError, UserError) as exc:
        message = exc.message if isinstance(exc, UserError) else f"{type(exc).__name__}: {exc}"
        raise ModelError(f"model file is incomplete or inconsistent ({message})", str(path)) from None
    return encoder


def _check_restored(encoder: Encoder) -> None:
    """Raise ValueError unless ``encoder``'s shared state is well formed and it generates a finite motion."""
    quaternion = np.asarray(encoder.reference_quaternion_, dtype=float)
    if quaternion.shape != (4,) or abs(np.linalg.norm(quaternion) - 1.0) > 1e-6:
        raise ValueError(f"reference_quaternion_ must be a unit quaternion of shape (4,), got {quaternion!r}")
    if np.shape(encoder.gripper_profile_) != (GRIPPER_PROFILE_SAMPLES,):
        raise ValueError(f"gripper_profile_ must have shape ({GRIPPER_PROFILE_SAMPLES},)")
    duration = encoder.mean_duration_
    if not isinstance(duration, (int, float)) or not 0 < duration <= MAX_DURATION:
        raise ValueError(f"mean_duration_ must be a positive number of seconds, got {duration!r}")
    start = Pose([0.3, 0.0, 0.3], quaternion)
    goal = Pose([0.35, 0.05, 0.25], quaternion)
    try:
        probe = encoder.generate(start, goal, dt=max(encoder.dt, PROBE_DT))
    except (ArithmeticError, RuntimeError) as exc:  # e.g. matmul of mis-shaped arrays: not a usable model
        raise ValueError(f"a test motion failed: {exc}") from None
    if not (np.all(np.isfinite(probe.position)) and np.all(np.isfinite(probe.quaternion))):
        raise ValueError("a test motion is not finite")


def _jsonable(value):
    if isinstance(value, dict):
        return {k: _jsonable(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [_jsonable(v) for v in value]
    if isinstance(value, np.generic):
        return value.item()
    if isinstance(value, np.ndarray):
        return value.tolist()
    return value
