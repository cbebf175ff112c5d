"""Rubber materials: hyperelastic laws, finite-strain Prony viscoelasticity, fitting, NBR 70 set.

Public API (SI units throughout):

* :mod:`.registry`: the hyperelastic laws by name (:data:`LAWS`, :func:`law`, :func:`register`,
  :func:`law_names`); the shipped ones live one per module in :mod:`.laws` (Mooney-Rivlin,
  neo-Hooke, Yeoh, each with its pure JAX energy of F) and are registered on import.
* :mod:`.hyperelastic`: :class:`Hyperelastic`, :func:`make_hyperelastic`,
  :func:`small_strain_moduli` (stresses and tangents by AD; kinematics in :mod:`.invariants`).
* :mod:`.viscoelastic`: :class:`Viscoelastic` (``init_state``, ``pk2_update``, complex and
  relaxation moduli), :func:`make_viscoelastic`, :func:`wlf_shift`.
* :mod:`.analytic` (closed-form homogeneous stresses), :mod:`.drivers` (the numerical test
  machine), :mod:`.hyperelastic_fit`, :mod:`.drucker`, :mod:`.prony_fit` (fits to test data and
  Drucker stability), :mod:`.fit_data` (their data files), :mod:`.library` (:func:`nbr70`: the
  paper's Mooney-Rivlin plus an assumed Prony series), :mod:`.plots`.

Importing this package imports no JAX: the registry and the laws are plain Python, and the
names of :mod:`.hyperelastic` and :mod:`.viscoelastic` load on first use. Theory and the
reasoning behind the defaults: ``docs/materials.md``.
"""

from __future__ import annotations

from importlib import import_module

from . import laws  # noqa: F401  (importing it registers the shipped laws)
from .registry import LAWS, Law, law, law_names, register

#: Public names loaded on first use (they import JAX), and their modules.
_LAZY = {
    "Hyperelastic": "hyperelastic",
    "make_hyperelastic": "hyperelastic",
    "small_strain_moduli": "hyperelastic",
    "Viscoelastic": "viscoelastic",
    "make_viscoelastic": "viscoelastic",
    "wlf_shift": "viscoelastic",
}


def __getattr__(name: str):
    if name in _LAZY:
        value = getattr(import_module(f".{_LAZY[name]}", __name__), name)
        globals()[name] = value
        return value
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


__all__ = [
    "LAWS",
    "Hyperelastic",
    "Law",
    "Viscoelastic",
    "law",
    "law_names",
    "make_hyperelastic",
    "make_viscoelastic",
    "register",
    "small_strain_moduli",
    "wlf_shift",
]
