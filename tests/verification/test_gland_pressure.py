"""The sealed pressure on a seal mounted in its gland: balances of the pressurised ring, the
wetted boundary, and the pressure carried through to the rod contact."""

from __future__ import annotations

from functools import cache

import numpy as np
import pytest

from sealehl.errors import SimulationError
from sealehl.models.gland_mount import GlandMount
from sealehl.models.gland_pressure import (
    GlandPressure,
    boundary_loop,
    contact_pressure,
    wetted_edges,
)
from sealehl.validation import gland as cases
from sealehl.validation._solid_meshes import rectangle

P = 0.5e6  # sealed pressure [Pa]: 0.29 G of the E = 5 MPa, nu = 0.45 rubber


@cache
def _pressurised():
    mount = GlandMount(cases.coarse_oring_mesh(), cases.neo_hooke(5e6, 0.45),
                       cases.oring_gland(0.15))
    mounted = mount.solve(steps=6)
    return mounted, GlandPressure(mount, P).solve(mounted, levels=8)


def test_outlet_flank_balances_the_sealed_pressure():
    _, res = _pressurised()
    F = res.mounted.wall_forces
    fx, fr = res.pressure_force
    # the seal rests on the outlet flank, away from the inlet one; nothing else pushes axially
    assert F["outlet_flank"][0] < 0 and F["inlet_flank"] == (0.0, 0.0)
    assert F["outlet_flank"][0] + fx == pytest.approx(0.0, abs=1e-9 * fx)  # Newton tolerance
    # the nodal rule of a follower pressure telescopes: p pi (r_end^2 - r_start^2) exactly
    r1, r2 = res.wetted_radii
    assert fx == pytest.approx(P * np.pi * (r2**2 - r1**2), rel=1e-12)
    # radial: walls + pressure = the hoop force (F-bar: 1e-4 of the rod force, as mounted)
    radial = sum(f[1] for f in F.values()) + fr
    assert radial == pytest.approx(res.mounted.hoop_force, abs=1e-4 * res.mounted.rod_force)


def test_pressure_reaches_the_rod_contact():
    """A nearly incompressible seal carries the sealed pressure through to its contacts
    (Pascal): the peak contact pressure on the rod rises by about p (measured 0.93 p; nu =
    0.45 and the shear the ring keeps take some: 15 %), so the seal still seals."""
    mounted, res = _pressurised()
    rise = res.mounted.rod_pressure.max() - mounted.rod_pressure.max()
    assert rise / P == pytest.approx(1.0, abs=0.15)
    assert res.mounted.rod_pressure.max() > P
    assert res.mounted.rod_contact_in_film


def test_wetted_edges_end_where_the_contact_pressure_reaches_the_sealed_pressure():
    """Pressure penetration: the oil wets the free surface and enters each contact as far as
    the contact pressure stays below its own; the chain ends on the rod and on the groove."""
    _, res = _pressurised()
    m = res.mounted
    nodes, counts = np.unique(res.wetted, return_counts=True)
    ends = nodes[counts == 1]
    pc = contact_pressure(_walls(), _walls().pressure_law, m.mesh.nodes + m.u)
    assert np.all(pc[ends] >= P) and np.all(pc[nodes[counts == 2]] < P)
    rod, groove = set(m.contact_sets["rod"].tolist()), set(m.contact_sets["bottom"].tolist())
    assert len(set(ends.tolist()) & rod) == 1 and len(set(ends.tolist()) & groove) == 1


@cache
def _walls():
    return GlandMount(cases.coarse_oring_mesh(), cases.neo_hooke(5e6, 0.45),
                      cases.oring_gland(0.15)).walls


def test_wetted_side_of_a_block():
    """A block pressed on the rod along its bottom and on the groove along its top: the
    pressure side (x-min) is its left side, all of it."""
    mesh = rectangle(2.0, 1.0, 4, 2)
    loop = boundary_loop(mesh.boundary_edges())
    assert np.array_equal(loop[1:, 0], loop[:-1, 1]) and loop[-1, 1] == loop[0, 0]
    pc = np.zeros(mesh.n_nodes)
    pc[mesh.node_sets["bottom"]] = pc[mesh.node_sets["top"]] = 2.0
    wet = wetted_edges(loop, pc, 1.0, mesh.nodes)
    left = set(mesh.node_sets["left"].tolist())
    assert wet.sum() == 2 and all(set(e.tolist()) <= left for e in loop[wet])
    pc[mesh.node_sets["bottom"][:2]] = 0.5  # the oil enters the contact up to the pressure
    wet = wetted_edges(loop, pc, 1.0, mesh.nodes)
    assert wet.sum() == 4  # two more edges along the bottom, up to the node pressed at 2
    with pytest.raises(SimulationError, match=r"sealed pressure \(3 Pa\) reaches round the "
                                              r"whole seal.*leaks"):
        wetted_edges(loop, pc, 3.0, mesh.nodes)  # pressed less than the oil everywhere


def test_felupe_gives_the_same_reactions_sealing():
    """FElupe on the same mesh (plain Q1, the same neo-Hooke), sealehl's contact sets with
    their normal displacements prescribed and the sealed pressure on sealehl's wetted edges
    as the nodal forces it has at that solution: the same equilibrium (measured 2e-12)."""
    pytest.importorskip("felupe")
    out = cases.felupe_sealed_reactions(P)
    for key in ("rod", "bottom", "max_node", "outlet_flank"):
        ours, theirs = out[key]
        assert ours == pytest.approx(theirs, rel=1e-6), key
    assert out["node_error"][0] < 1e-6
