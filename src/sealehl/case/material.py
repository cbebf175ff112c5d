"""The ``[material]`` section: the seal rubber's hyperelastic law and optional Prony series.

Driven by the law registry (:data:`sealehl.materials.registry.LAWS`): the allowed ``model``
names, the parameter fields with their units, which parameters a law needs, and its small-strain
moduli (G > 0, K = 2 / D1 not far below G) all come from the law's entry, so a new law (a module
in :mod:`sealehl.materials.laws`) needs no change here.
"""

from __future__ import annotations

from typing import Annotated, Any, Literal

from pydantic import BeforeValidator, Field, create_model, model_validator
from pydantic_core import PydanticCustomError

from ..materials.registry import LAWS, Law
from .quantities import Density, PositiveTime, Section, quantity

#: Smallest bulk / shear modulus ratio K / G of [material] (K / G = 0.001: Poisson ratio -0.9985).
MIN_BULK_RATIO = 1e-3


def _expected(names: list[str]) -> str:
    """``'a', 'b' or 'c'`` (as pydantic lists the values of a Literal)."""
    shown = [repr(n) for n in names]
    return shown[0] if len(shown) == 1 else f"{', '.join(shown[:-1])} or {shown[-1]}"


def _known_law(value: Any) -> Any:
    if not isinstance(value, str) or value not in LAWS:
        raise PydanticCustomError("literal_error", "Input should be {expected}",
                                  {"expected": _expected(list(LAWS))})
    return value


def _parameters() -> dict[str, str]:
    """Every parameter of the registered laws -> its dimension: the isochoric constants in order
    of first appearance, then D1 (every law's last)."""
    params = {k: d for law in LAWS.values() for k, d in law.parameters.items() if k != "D1"}
    return {**params, "D1": "inverse_pressure"}


def _description(name: str) -> str:
    if name == "D1":
        return "D1 = 2/K, e.g. \"0.0257 1/MPa\""
    users = [law.name for law in LAWS.values() if name in law.parameters]
    return f"{', '.join(users)}" + (" only" if len(users) < len(LAWS) else "")


class _MaterialChecks(Section):
    """The checks of a ``[material]`` section against its law's registry entry."""

    @property
    def law(self) -> Law:
        """The registry entry of ``model``."""
        return LAWS[self.model]

    @model_validator(mode="after")
    def _check_parameters(self) -> _MaterialChecks:
        law = self.law
        optional = law.optional
        need = tuple(k for k in law.parameters if k not in optional)
        missing = [k for k in need if getattr(self, k) is None]
        if missing:
            raise ValueError(
                f"model = {self.model!r} needs {', '.join(need)}; missing {', '.join(missing)}"
            )
        foreign = [
            k for k in type(self).model_fields if k in _PARAMETERS and k != "D1"
            and k not in need + optional and getattr(self, k) is not None
        ]
        if foreign:
            raise ValueError(
                f"{foreign[0]} does not belong to model = {self.model!r} (it takes "
                f"{', '.join(need + optional)})"
            )
        given = {k: getattr(self, k) for k in law.parameters if getattr(self, k) is not None}
        shear, bulk = law.small_strain_moduli(**given)
        if not shear > 0.0:
            raise ValueError(
                f"the small-strain shear modulus {law.shear_formula} = {shear} Pa must be "
                "positive"
            )
        if not bulk >= MIN_BULK_RATIO * shear:
            raise ValueError(
                f"D1 = {self.D1:g} 1/Pa gives a bulk modulus K = 2 / D1 = {bulk:.3g} Pa below "
                f"{MIN_BULK_RATIO:g} x the shear modulus {law.shear_formula} = {shear:.3g} Pa "
                "(Poisson ratio near -1); rubber has K >> G, e.g. D1 = \"0.0257 1/MPa\""
            )
        if isinstance(self.prony, list):
            g = [p[0] for p in self.prony]
            if not self.prony or any(not 0.0 <= x < 1.0 for x in g) or not sum(g) < 1.0:
                raise ValueError(
                    f"prony table {self.prony}: needs one or more [g, tau] pairs with "
                    "0 <= g < 1, sum of g < 1 and tau > 0, e.g. [[0.3, \"0.1 s\"], [0.2, \"10 s\"]]"
                )
        return self


#: The parameter fields of [material] (name -> units dimension), from the registered laws.
_PARAMETERS = _parameters()

#: ``[material]``: ``model`` (a registered law), its parameters, ``density`` and ``prony``.
Material = create_model(
    "Material",
    __base__=_MaterialChecks,
    __module__=__name__,
    __doc__="""The seal rubber: a hyperelastic law (ABAQUS convention) and an optional Prony series.

    The hyperelastic constants are the long-term (relaxed) response; ``prony`` adds isochoric
    relaxation: "nbr70" (bundled, assumed series), "none", or a table of [g, tau] pairs (g the
    ABAQUS-normalized modulus fractions, sum < 1). See docs/materials.md.
    """,
    model=(Annotated[str, BeforeValidator(_known_law)],
           Field("mooney-rivlin", description="the hyperelastic law, e.g. \"mooney-rivlin\"")),
    **{name: (quantity(dim, positive=name == "D1") | None,
              Field(None, description=_description(name)))
       for name, dim in _PARAMETERS.items()},
    density=(Density, Field(1250.0, description="rubber density (NBR 70: ~1.25 g/cm^3)")),
    prony=(Literal["nbr70", "none"] | list[tuple[float, PositiveTime]],
           Field("none", description='"nbr70", "none" or [[g, tau], ...]')),
)
