"""The Broad Learning System's hyperparameters, defined once and loadable without numpy.

``skilldsl check`` validates a policy's ``hyperparameters`` from this table, and
:class:`~skilldsl.learning.bls.BroadLearningSystem` checks its own settings with it (a test keeps it equal
to the constructor's signature).
"""

from __future__ import annotations

from skilldsl.hyperparameters import Param

ACTIVATION_NAMES = ("linear", "tanh", "sigmoid", "relu")
SCALINGS = ("zscore", "minmax", "none")
#: what ``predict`` does with an output outside the range of the outputs trained on (scikit-learn's
#: ``IsotonicRegression(out_of_bounds=...)``): return it, clip it into the range, or raise
OUT_OF_RANGE = ("allow", "clip", "raise")
_POSITIVE = {"low": 0.0, "open_low": True}

BLS_PARAMS = (Param("n_feature_groups", ("int",), 10, low=1),
              Param("nodes_per_group", ("int",), 10, low=1),
              Param("n_enhancement", ("int",), 100, low=1),
              Param("ridge", ("float",), 1e-6, **_POSITIVE),
              Param("shrinkage", ("float",), 0.8, **_POSITIVE),
              Param("feature_activation", ("str",), "linear", choices=ACTIVATION_NAMES),
              Param("enhancement_activation", ("str",), "tanh", choices=ACTIVATION_NAMES),
              Param("sparse_autoencoder", ("bool",), False),
              Param("input_scaling", ("str",), "zscore", choices=SCALINGS),
              Param("output_scaling", ("str",), "zscore", choices=SCALINGS),
              Param("out_of_range", ("str",), "allow", choices=OUT_OF_RANGE),
              Param("seed", ("int",), 0, low=0))


def bls_param_names() -> list[str]:
    return [param.name for param in BLS_PARAMS]
