"""The scikit-learn base of skilldsl's estimators (the encoders and the BLS).

:class:`Estimator` is a :class:`sklearn.base.BaseEstimator`: ``get_params``, ``set_params``, ``clone`` and
``repr`` are scikit-learn's. Each estimator declares its parameters once, as a table of
:class:`~skilldsl.hyperparameters.Param` (numpy-free, read by ``skilldsl check``); from it come the
``_parameter_constraints`` scikit-learn validates, and :meth:`Estimator.check_params` checks them first with
skilldsl's messages (a user error, exit 2, not a traceback). Fitted state is tested with
:func:`sklearn.utils.validation.check_is_fitted`, which raises the one :class:`NotFittedError`.

scikit-learn takes about a second to import, so only the modules that fit or run models import this one.
"""

from __future__ import annotations

from numbers import Integral, Real
from typing import ClassVar

from sklearn.base import BaseEstimator
from sklearn.exceptions import NotFittedError
from sklearn.utils._param_validation import Interval, StrOptions  # the types of _parameter_constraints
from sklearn.utils.validation import check_is_fitted

from skilldsl.errors import UserError
from skilldsl.hyperparameters import Param, check

__all__ = ["Estimator", "NotFittedError", "parameter_constraints"]


def parameter_constraints(params: tuple[Param, ...]) -> dict[str, list]:
    """scikit-learn's ``_parameter_constraints`` for a table of parameters (list items are not checked)."""
    return {param.name: [constraint for kind in param.kinds for constraint in _constraints(param, kind)]
            for param in params}


def _constraints(param: Param, kind: str) -> list:
    if kind == "None":
        return [None]
    if kind == "bool":
        return ["boolean"]
    if kind == "str":
        return [StrOptions(set(param.choices))] if param.choices else [str]
    if kind == "list":
        return [list, tuple]
    closed = {(True, True): "both", (True, False): "left", (False, True): "right", (False, False): "neither"}
    ends = (param.low is not None and not param.open_low, param.high is not None and not param.open_high)
    if kind == "float":
        return [Interval(Real, param.low, param.high, closed=closed[ends])]
    low, high = (None if bound is None else int(bound) for bound in (param.low, param.high))
    return [Interval(Integral, low, high, closed=closed[ends])]


class Estimator(BaseEstimator):
    """A scikit-learn estimator whose parameters are a declared table (``_params``)."""

    #: the declared parameters, in constructor order
    _params: ClassVar[tuple[Param, ...]] = ()
    #: what the estimator is called in messages ("encoder", "BLS") and the attribute that exists once fitted
    _kind: ClassVar[str] = "estimator"
    _fitted_attribute: ClassVar[str] = ""

    def _owner(self) -> str:
        """The estimator's name in messages (``encoder 'gmr'`` has owner "gmr")."""
        return ""

    def check_params(self) -> None:
        """UserError (skilldsl's message) for the first parameter the table refuses, then scikit-learn's
        validation of ``_parameter_constraints``."""
        for param in self._params:
            check(self._owner(), param, getattr(self, param.name), what=self._kind)
        try:
            self._validate_params()
        except ValueError as error:  # InvalidParameterError: our table and the constraints disagree
            raise UserError(str(error)) from None

    def set_params(self, **params) -> Estimator:
        """scikit-learn's ``set_params``; an unknown name is a UserError listing the known ones."""
        names = self._get_param_names()
        for name in params:
            if name not in names:
                raise self._unknown_parameter(name, names)
        return super().set_params(**params)

    def _unknown_parameter(self, name: str, names: list[str]) -> Exception:
        return UserError(f"{type(self).__name__} has no hyperparameter {name!r} (has: {', '.join(names)})")

    def check_fitted(self, message: str) -> None:
        """:class:`NotFittedError` with ``message`` unless fitted."""
        check_is_fitted(self, self._fitted_attribute or None, msg=message)
