"""Encoders and the BLS are scikit-learn estimators: clone, get_params/set_params, declared constraints that
scikit-learn validates (skilldsl's message first), check_is_fitted and one NotFittedError."""

from __future__ import annotations

import numpy as np
import pytest
from analytic_demos import make_demos
from sklearn.base import clone
from sklearn.exceptions import NotFittedError
from sklearn.utils._param_validation import InvalidParameterError
from sklearn.utils.validation import check_is_fitted

import skilldsl.encoders
import skilldsl.learning
from skilldsl.encoders import make_encoder
from skilldsl.errors import UserError
from skilldsl.learning import BLSInputError, BroadLearningSystem

#: a non-default setting of every estimator
CONFIGURED = {"dmp": {"n_basis": 12, "beta_z": 5.0}, "rdmp": {"min_span": 0.01, "n_basis": 8},
              "gmr": {"n_components": "auto", "init": "kmeans"}, "tpgmm": {"exact_endpoints": False, "tol": 1e-3},
              "gcbc": {"hidden": (16, 8), "epochs": 3, "corrective_noise": [0.02]}}
#: a value each refuses, and the message
REFUSED = {"dmp": ("basis_overlap", 1.5, "encoder 'dmp': basis_overlap must be a number in (0, 1), got 1.5"),
           "rdmp": ("min_span", -1.0, "encoder 'rdmp': min_span must be a positive number, got -1.0"),
           "gmr": ("init", "random", "encoder 'gmr': init must be one of 'phase', 'kmeans', got 'random'"),
           "tpgmm": ("n_init", 0, "encoder 'tpgmm': n_init must be an integer between 1 and 100, got 0"),
           "gcbc": ("activation", "gelu", "encoder 'gcbc': activation must be one of 'relu', 'tanh', got 'gelu'")}


def estimators():
    return [(name, make_encoder(name, **settings)) for name, settings in CONFIGURED.items()] + \
        [("bls", BroadLearningSystem(n_enhancement=7, feature_activation="relu", seed=3))]


@pytest.mark.parametrize("name, estimator", estimators(), ids=[name for name, _ in estimators()])
def test_clone_and_get_params_round_trip(name, estimator):
    given = CONFIGURED.get(name, {"n_enhancement": 7, "feature_activation": "relu", "seed": 3})
    params = estimator.get_params()
    assert {key: params[key] for key in given} == given
    copy = clone(estimator)
    assert copy is not estimator and type(copy) is type(estimator) and copy.get_params() == params
    changed = {"ridge": 0.5} if name == "bls" else {"dt": 0.05}
    assert estimator.set_params(**changed) is estimator
    assert clone(estimator).get_params() == estimator.get_params() != params
    assert repr(copy).startswith(f"{type(estimator).__name__}(")


@pytest.mark.parametrize("name", list(CONFIGURED))
def test_get_params_are_the_constructor_arguments(name):
    cls = skilldsl.encoders.encoder_class(name)
    defaults = {param.name: param.default for param in cls.spec.hyperparameters}
    assert cls().get_params() == defaults
    assert cls(**CONFIGURED[name]).get_params() == {**defaults, **CONFIGURED[name]}


@pytest.mark.parametrize("name", list(REFUSED))
def test_constraints_refuse_with_our_message_and_in_scikit_learn(name):
    key, value, message = REFUSED[name]
    encoder = make_encoder(name, **{key: value})
    with pytest.raises(UserError) as error:
        encoder.fit(make_demos(2))
    assert error.value.message == message
    with pytest.raises(InvalidParameterError, match=key):  # the declared _parameter_constraints
        encoder._validate_params()
    make_encoder(name)._validate_params()


def test_bls_constraints_and_unknown_names():
    with pytest.raises(BLSInputError, match="error: ridge must be a positive number, got 0.0$"):
        BroadLearningSystem(ridge=0.0).fit(np.zeros((4, 1)), np.zeros(4))
    with pytest.raises(InvalidParameterError, match="ridge"):
        BroadLearningSystem(ridge=0.0)._validate_params()
    with pytest.raises(BLSInputError, match="has no hyperparameter 'rige'"):
        BroadLearningSystem().set_params(rige=1.0)
    with pytest.raises(UserError, match="encoder 'gmr' has no hyperparameter 'k'"):
        make_encoder("gmr").set_params(k=2)


def test_one_not_fitted_error_from_check_is_fitted():
    assert skilldsl.encoders.NotFittedError is skilldsl.learning.NotFittedError is NotFittedError
    demos = make_demos(2)
    encoder = make_encoder("dmp", n_basis=10)
    with pytest.raises(NotFittedError, match="this DMP is not fitted yet"):
        encoder.generate(demos[0].start, demos[0].goal)
    with pytest.raises(NotFittedError):
        check_is_fitted(encoder)
    check_is_fitted(encoder.fit(demos))
    bls = BroadLearningSystem(n_enhancement=5)
    with pytest.raises(NotFittedError, match="this BroadLearningSystem is not fitted yet"):
        bls.predict(np.zeros((2, 1)))
    check_is_fitted(bls.fit(np.linspace(0, 1, 20)[:, None], np.linspace(0, 1, 20)))
