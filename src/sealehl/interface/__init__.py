"""The seal–rod interface on the film-zone nodes: every force between seal and rod, by physics.

=====================================================  ==========================================
physical term                                          module
=====================================================  ==========================================
rigid rod, gap h_i and normal n_i; nodal areas A_i     :mod:`.geometry` (:class:`RigidRod`,
(paper Eq. 3, ×width or ×2πr), used by all below       :func:`gap`, :func:`nodal_areas`)
asperity pressure p_solid(h) A_i n_i on the nodes      :mod:`.asperity` (:class:`RigidContact`,
(Persson table or penalty walls) with its tangent      :func:`hard_wall`, :func:`smooth_wall`)
solid friction -tau A_i: stick/slip return mapping,    :mod:`.friction` (:class:`Coulomb`,
cone mu p (Coulomb) or tau_0 A/A0 (paper Eq. 14)       :class:`ContactAreaFriction`,
                                                       :data:`FRICTION_LAWS`, :func:`register`)
film residual on the moving nodes, fluid pressure      :mod:`.fluid` (:class:`FilmInterface`,
and shear forces A_i (p n + tau t) (Eq. 1-2, 9),       :class:`InterfaceConstants`,
mean seal velocity ubar (Eq. 15)                       :class:`InterfaceInputs`)
=====================================================  ==========================================

The Persson contact curves p_solid(h) and A/A0(h) themselves are :mod:`sealehl.contact`; the
finite elements that receive the asperity forces are :mod:`sealehl.solid` (which knows the
contact only as an object with ``nodes``, ``groups`` and ``blocks``).
"""

from .asperity import RigidContact, default_hard_wall, hard_wall, smooth_wall
from .fluid import (
    FilmInterface,
    InterfaceConstants,
    InterfaceInputs,
    film_gap,
    pack,
    profiles,
    unpack,
)
from .friction import FRICTION_LAWS, ContactAreaFriction, Coulomb, ElasticSlip, register
from .geometry import RigidRod, gap, nodal_areas, tributary_area

__all__ = [
    "FRICTION_LAWS",
    "ContactAreaFriction",
    "Coulomb",
    "ElasticSlip",
    "FilmInterface",
    "InterfaceConstants",
    "InterfaceInputs",
    "RigidContact",
    "RigidRod",
    "default_hard_wall",
    "film_gap",
    "gap",
    "hard_wall",
    "nodal_areas",
    "pack",
    "profiles",
    "register",
    "smooth_wall",
    "tributary_area",
    "unpack",
]
