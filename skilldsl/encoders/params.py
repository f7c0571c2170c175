"""What each encoder accepts: its hyperparameters and its per-call parameters, defined once (no numpy).

``skilldsl check``, skill.yaml, ``train --set``, the compiler and the skill action read this table; each
built-in encoder class takes its :class:`EncoderSpec` from it (``Encoder.spec``) and checks its settings with
it before fitting. A test keeps it equal to the constructors' signatures. Encoders registered by users get a
spec derived from their class (see :func:`skilldsl.encoders.base.register_encoder`).

A skill call accepts :data:`SKILL_CALL_PARAMS` with every encoder, plus the encoder's own ``call_params``.
``temporal_scale`` is native to ``gmr`` and ``tpgmm``; with the other encoders the skill scales the duration
(:func:`scales_duration`).
"""

from __future__ import annotations

from dataclasses import dataclass

from skilldsl.errors import UserError
from skilldsl.files.limits import (
    DEFAULT_DT,
    MAX_BASIS_FUNCTIONS,
    MAX_COMPONENTS,
    MAX_DT,
    MAX_DURATION,
    MAX_ITERATIONS,
    MAX_LAYER_WIDTH,
    MAX_SAMPLES,
    MIN_DT,
)
from skilldsl.hyperparameters import Param, by_name, check

TEMPORAL_SCALE = Param("temporal_scale", ("float",), 1.0, low=0.5, high=2.0)
#: how far the motion may end from its goal: (position [m], angle [rad]) as ``(5 mm, 3 deg)``; false: anywhere
GOAL_TOLERANCE = Param("tolerance", ("list", "bool"), None, low=0.0, open_low=True, size=2)
#: the unexpected wrist force [N] that fails the motion (:mod:`skilldsl.perception.contact`); false: none
CONTACT_FORCE = Param("contact", ("float", "bool"), None, low=0.0, open_low=True)
#: per-call parameters of every skill, whatever its encoder
SKILL_CALL_PARAMS = (Param("duration", ("float", "None"), None, low=0.0, high=MAX_DURATION, open_low=True),
                     Param("dt", ("float",), DEFAULT_DT, low=MIN_DT, high=MAX_DT), TEMPORAL_SCALE,
                     GOAL_TOLERANCE, CONTACT_FORCE)

_SHARED = (Param("dt", ("float",), DEFAULT_DT, low=MIN_DT, high=MAX_DT),
           Param("smoothing_s", ("float",), 0.0, low=0.0, high=MAX_DURATION))
_POSITIVE = {"low": 0.0, "open_low": True}
_DMP = (Param("n_basis", ("int",), 100, low=1, high=MAX_BASIS_FUNCTIONS),
        Param("alpha_z", ("float",), 25.0, **_POSITIVE),
        Param("beta_z", ("float", "None"), None, **_POSITIVE),
        Param("alpha_s", ("float",), 1.0, **_POSITIVE),
        Param("temporal_scaling", ("float",), 1.0, **_POSITIVE),
        Param("basis_overlap", ("float",), 0.5, low=0.0, high=1.0, open_low=True, open_high=True),
        Param("convergence_tol", ("float",), 1e-4, **_POSITIVE),
        Param("max_duration_factor", ("float",), 1.1, low=1.0, high=100.0))
#: the mixture settings gmr and tpgmm share
MIXTURE = (Param("n_components", ("int", "str"), 3, low=1, high=MAX_COMPONENTS, choices=("auto",)),
           Param("max_components", ("int",), 8, low=1, high=MAX_COMPONENTS),
           Param("reg_covar", ("float",), 1e-6, low=0.0),
           Param("max_iter", ("int",), 300, low=1, high=MAX_ITERATIONS),
           Param("tol", ("float",), 1e-4, low=0.0),
           Param("n_init", ("int",), 1, low=1, high=100),
           Param("seed", ("int",), 0, low=0),
           Param("init", ("str",), "phase", choices=("phase", "kmeans")))
_GCBC = (Param("hidden", ("list",), (128, 128, 128, 64), low=1, high=MAX_LAYER_WIDTH),
         Param("activation", ("str",), "relu", choices=("relu", "tanh")),
         Param("learning_rate", ("float",), 1e-3),
         Param("epochs", ("int",), 150, low=1, high=MAX_ITERATIONS),
         Param("batch_size", ("int",), 128, low=1, high=MAX_SAMPLES),
         Param("weight_decay", ("float",), 0.0),
         Param("seed", ("int",), 0),
         Param("position_tolerance", ("float",), 0.002, **_POSITIVE),
         Param("orientation_tolerance_deg", ("float",), 1.0, **_POSITIVE),
         Param("horizon_factor", ("float",), 3.0, low=1.0, high=100.0),
         Param("min_phase", ("float",), 0.5),
         Param("trim_to_closest", ("bool",), True),
         Param("goal_relative", ("bool",), True),
         Param("path_step", ("float",), 0.003, low=0.0),
         Param("attractor_rate", ("float",), 0.1, low=0.0, high=1.0),
         Param("attractor_radius", ("float",), 0.03, low=0.0),
         Param("hindsight_goals", ("int",), 0, low=0, high=1000),
         Param("hindsight_min_fraction", ("float",), 0.5, low=0.0, high=1.0),
         Param("corrective_noise", ("list",), (0.01, 0.04, 0.1), low=0.0),
         Param("corrective_copies", ("int",), 2, low=0),
         Param("corrective_gain", ("float",), 0.06, low=0.0, high=1.0),
         Param("rotation_noise_per_m", ("float",), 0.5, low=0.0),
         Param("verbose", ("bool",), True))


@dataclass(frozen=True)
class EncoderSpec:
    """An encoder's name, hyperparameters (constructor order), own per-call parameters, and the module that
    defines its class (built-ins; empty for registered classes)."""

    name: str
    hyperparameters: tuple[Param, ...]
    call_params: tuple[Param, ...] = ()
    module: str = ""

    def hyperparameter(self, name: str) -> Param:
        """The hyperparameter ``name``; UserError listing the encoder's when there is none."""
        found = by_name(self.hyperparameters).get(name)
        if found is None:
            raise UserError(f"encoder {self.name!r} has no hyperparameter {name!r} (has: "
                            f"{', '.join(self.hyperparameter_names())})")
        return found

    def hyperparameter_names(self) -> list[str]:
        return [param.name for param in self.hyperparameters]

    def skill_call_params(self) -> dict[str, Param]:
        """Per-call parameters a skill with this encoder accepts, by name."""
        return {**by_name(SKILL_CALL_PARAMS), **by_name(self.call_params)}


_BUILTIN = (EncoderSpec("dmp", _DMP + _SHARED, module="skilldsl.encoders.dmp"),
            EncoderSpec("rdmp", _DMP + (Param("min_span", ("float",), 1e-3, **_POSITIVE),) + _SHARED,
                        (Param("shape_scale", ("list",), (1.0, 1.0)),), module="skilldsl.encoders.rdmp"),
            EncoderSpec("gmr", MIXTURE + _SHARED, (TEMPORAL_SCALE,), module="skilldsl.encoders.gmr"),
            EncoderSpec("tpgmm", MIXTURE + (Param("exact_endpoints", ("bool",), True),) + _SHARED,
                        (TEMPORAL_SCALE,), module="skilldsl.encoders.tpgmm"),
            EncoderSpec("gcbc", _GCBC + _SHARED, module="skilldsl.encoders.gcbc"))
_SPECS: dict[str, EncoderSpec] = {spec.name: spec for spec in _BUILTIN}


def builtin_spec(name: str) -> EncoderSpec | None:
    return next((spec for spec in _BUILTIN if spec.name == name), None)


def add_spec(spec: EncoderSpec) -> None:
    """Make ``spec`` known (an encoder registered by a user, or a built-in replaced)."""
    _SPECS[spec.name] = spec


def encoder_names() -> list[str]:
    """The built-in and registered encoders, then the plugins' (:mod:`skilldsl.plugins`, loaded now)."""
    return [*_SPECS, *(name for name in plugin_encoders() if name not in _SPECS)]


def encoder_spec(name: str) -> EncoderSpec:
    """The spec of encoder ``name`` (the plugins are loaded only when it is neither built in nor registered);
    UserError listing every encoder when there is none."""
    spec = _SPECS.get(name)
    if spec is None:
        cls = plugin_encoders().get(name)
        if cls is None:
            raise UserError(f"unknown encoder {name!r} (available: {', '.join(encoder_names())})")
        spec = cls.spec
    return spec


def known_encoder(name: str) -> bool:
    try:
        encoder_spec(name)
    except UserError:
        return False
    return True


def plugin_encoders() -> dict[str, type]:
    """The encoder classes the plugins add, by name (loads the plugins)."""
    from skilldsl.plugins import encoders

    return encoders()


def check_hyperparameter(encoder: str, key: str, value) -> None:
    """UserError when ``key`` is not a hyperparameter of ``encoder`` or ``value`` is not one it accepts."""
    check(encoder, encoder_spec(encoder).hyperparameter(key), value)


def scales_duration(encoder: str) -> bool:
    """True when a skill with ``encoder`` applies ``temporal_scale`` by scaling the duration itself."""
    return "temporal_scale" not in by_name(encoder_spec(encoder).call_params)
