"""What both estimators share: scikit-learn style parameters and the fitted check."""

from __future__ import annotations

import inspect

from som.errors import NotFittedError, SomParameterError


class ParamsMixin:
    """``get_params`` / ``set_params`` / ``repr`` from the ``__init__`` signature.

    Subclasses store every ``__init__`` argument under its own name, unchanged,
    implement :meth:`validate_params` (called by ``set_params`` and ``fit``),
    and name in ``_fitted_attribute`` the learned attribute that ``fit`` sets.
    """

    _fitted_attribute = ""

    @classmethod
    def _param_names(cls) -> list[str]:
        sig = inspect.signature(cls.__init__)
        return [p for p in sig.parameters if p != "self"]

    def get_params(self, deep: bool = True) -> dict:
        """The constructor parameters by name.

        With ``deep=True``, parameters of nested estimators are included too,
        as ``"<name>__<param>"``.
        """
        out = {name: getattr(self, name) for name in self._param_names()}
        if deep:
            for name, value in list(out.items()):
                if isinstance(value, ParamsMixin):
                    out.update({f"{name}__{k}": v for k, v in value.get_params().items()})
        return out

    def set_params(self, **params: object) -> ParamsMixin:
        """Set constructor parameters (``"<name>__<param>"`` reaches nested ones); returns self."""
        valid = self._param_names()
        for key, value in params.items():
            name, _, sub = key.partition("__")
            if name not in valid:
                raise SomParameterError(
                    f"{type(self).__name__} has no parameter {name!r}; valid ones are {valid}"
                )
            if sub:
                getattr(self, name).set_params(**{sub: value})
            else:
                setattr(self, name, value)
        self.validate_params()
        return self

    def validate_params(self) -> None:  # pragma: no cover - every subclass overrides it
        """Raise :class:`~som.errors.SomParameterError` if a parameter is invalid."""
        raise NotImplementedError

    @property
    def is_fitted(self) -> bool:
        """Whether ``fit``, ``partial_fit`` or ``load`` has given this estimator its state."""
        return hasattr(self, self._fitted_attribute)

    def check_fitted(self) -> None:
        """Raise :class:`~som.errors.NotFittedError` unless :attr:`is_fitted`."""
        if not self.is_fitted:
            raise NotFittedError(
                f"this {type(self).__name__} is not fitted yet; call fit() or load() first"
            )

    def __repr__(self) -> str:
        sig = inspect.signature(type(self).__init__)
        shown = []
        for name in self._param_names():
            value = getattr(self, name)
            default = sig.parameters[name].default
            if default is inspect.Parameter.empty or _differs(value, default):
                shown.append(f"{name}={value!r}")
        return f"{type(self).__name__}({', '.join(shown)})"


def _differs(value: object, default: object) -> bool:
    """Whether a parameter differs from its default (arrays compare as different)."""
    if value is default:
        return False
    try:
        return bool(value != default)
    except (TypeError, ValueError):
        return True
