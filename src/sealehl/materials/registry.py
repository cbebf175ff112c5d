"""The registry of hyperelastic laws: one :class:`Law` entry per law, read by everything else.

A law is an isochoric energy W(I1bar, I2bar) that is linear in its constants, plus the shared
ABAQUS volumetric part U(J) = (J - 1)^2 / D1 (:mod:`.invariants`). Its entry gives what the rest
of sealehl needs and nothing is listed elsewhere: the parameter names with their units
(the case's ``[material]`` section), the energy (stresses and tangents by AD in
:mod:`.hyperelastic`, the test machine :mod:`.drivers`, Drucker stability), the small-strain
shear modulus, the closed-form derivatives W1, W2 (the homogeneous stresses of
:mod:`.analytic`) and the linear fit basis (:mod:`.hyperelastic_fit`).

The shipped laws live one per module in :mod:`sealehl.materials.laws` and register themselves
when ``sealehl.materials`` is imported (which Python does before any of its submodules, this one
included). A test or a plug-in adds one with :func:`register`. This module imports no JAX.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field

from ..errors import CaseError, close_match_hint
from ..units import RANGES


@dataclass(frozen=True, kw_only=True)
class Law:
    """One hyperelastic law (ABAQUS convention, SI units).

    Parameters
    ----------
    name
        The name in case files and on the command line, e.g. ``"mooney-rivlin"``.
    parameters
        Parameter name -> units dimension (a key of :data:`sealehl.units.RANGES`), in order:
        the isochoric constants, then ``"D1"`` (``"inverse_pressure"``, D1 = 2/K), e.g.
        ``{"C10": "pressure", "C01": "pressure", "D1": "inverse_pressure"}``.
    optional
        Parameters that may be omitted; an omitted one is 0 (Yeoh's C20, C30).
    psi
        Isochoric energy ``psi(I1b, I2b, *iso)`` [Pa], ``iso`` the isochoric constants in the
        order of ``parameters`` (also callable by keyword). Plain arithmetic: it takes floats,
        numpy and JAX arrays (JAX differentiates it for the stresses).
    psi_derivatives
        ``(W1, W2) = (dpsi/dI1b, dpsi/dI2b)`` in closed form, numpy arrays shaped like ``I1b``
        (``psi_derivatives(I1b, I2b, *iso)``): the independent reference of :mod:`.analytic`.
    fit_basis
        ``fit_basis(I1, I2, a1, a2)`` -> one column per isochoric constant c_k of the
        incompressible nominal stress P = a1 W1 + a2 W2 = sum_k c_k column_k (W is linear in
        its constants), at invariants I1, I2 of the test's stretches (:mod:`.hyperelastic_fit`).
    shear_modulus
        Small-strain shear modulus G(*iso) [Pa].
    shear_formula
        G as text for messages, e.g. ``"2 (C10 + C01)"``.
    description
        One line: the energy, e.g. ``"W = C10 (I1bar - 3) + C01 (I2bar - 3)"``.
    """

    name: str
    parameters: dict[str, str] = field(hash=False)
    optional: tuple[str, ...] = ()
    psi: Callable
    psi_derivatives: Callable
    fit_basis: Callable
    shear_modulus: Callable
    shear_formula: str
    description: str

    @property
    def iso_parameters(self) -> tuple[str, ...]:
        """The isochoric constants (every parameter but D1), in order."""
        return tuple(k for k in self.parameters if k != "D1")

    def iso_values(self, params: dict) -> list:
        """The isochoric constants of ``params`` in order; an omitted optional one is 0."""
        return [params[k] if k in params or k not in self.optional else 0.0
                for k in self.iso_parameters]

    def small_strain_shear_modulus(self, **params: float) -> float:
        """G [Pa] from the constants (D1 and omitted optional ones allowed)."""
        return self.shear_modulus(*self.iso_values(params))

    def small_strain_moduli(self, **params: float) -> tuple[float, float]:
        """(G, K) [Pa]: G from :attr:`shear_modulus`, K = 2 / D1."""
        return float(self.small_strain_shear_modulus(**params)), 2.0 / float(params["D1"])


#: The registered laws by name, in registration order (the shipped ones alphabetically).
LAWS: dict[str, Law] = {}


def register(law: Law) -> Law:
    """Add ``law`` to :data:`LAWS` and return it; its parameters are checked (a ValueError
    names what is wrong). Registering a name again replaces the entry."""
    dims = list(law.parameters.values())
    if not law.parameters or list(law.parameters)[-1] != "D1" or dims[-1] != "inverse_pressure":
        raise ValueError(f"law {law.name!r}: parameters {law.parameters} must end with "
                         "\"D1\": \"inverse_pressure\" (the volumetric part (J - 1)^2 / D1)")
    unknown = [d for d in dims if d not in RANGES]
    if unknown:
        raise ValueError(f"law {law.name!r}: dimension {unknown[0]!r} is not one of "
                         f"sealehl.units.RANGES ({', '.join(RANGES)})")
    extra = [k for k in law.optional if k not in law.iso_parameters]
    if extra:
        raise ValueError(f"law {law.name!r}: optional parameter {extra[0]!r} is not one of its "
                         f"isochoric parameters {law.iso_parameters}")
    LAWS[law.name] = law
    return law


def law(name: str) -> Law:
    """The registered law ``name``; an unknown name raises CaseError (a ValueError) naming the
    allowed laws and a close match."""
    if name not in LAWS:
        raise CaseError(
            f"hyperelastic model {name!r}: unknown.{close_match_hint(name, LAWS)} "
            f"Allowed: {', '.join(LAWS)}"
        )
    return LAWS[name]


def law_names() -> list[str]:
    """Names of the registered laws (accepted by :func:`~.hyperelastic.make_hyperelastic`)."""
    return list(LAWS)
