"""Dynamics of the FE solid: generalized-alpha against linear modal theory and energy balance."""

from __future__ import annotations

import numpy as np
import pytest
import scipy.linalg as sla
import scipy.sparse as sp

from sealehl.materials.hyperelastic import make_hyperelastic
from sealehl.solid.holder import DofMap
from sealehl.solid.model import SolidModel
from sealehl.solid.system import SolidSystem
from sealehl.solver.integrators import GeneralizedAlpha
from sealehl.validation._solid_meshes import rectangle

E, NU, RHO = 1.0e6, 0.3, 1000.0
L, H = 0.1, 0.01


@pytest.fixture(scope="module")
def beam():
    G = E / (2 * (1 + NU))
    K = E / (3 * (1 - 2 * NU))
    mat = make_hyperelastic("neo-hooke", C10=G / 2, D1=2 / K)
    mesh = rectangle(L, H, 16, 3)
    model = SolidModel(mesh, mat, plane="strain", density=RHO)
    dm = DofMap(mesh.n_nodes, fixed=[(mesh.node_sets["left"], 0), (mesh.node_sets["left"], 1)])
    system = SolidSystem(model, dm)
    M = system.mass()
    _, K0, _ = system(np.zeros(dm.n_eq), {})
    w2, modes = sla.eigh(K0.toarray(), M.toarray())
    tip = dm.node_eqs(mesh.node_sets["right"])[-1, 1]
    return system, model, dm, M, np.sqrt(w2[0]), modes[:, 0], tip


def _run(beam, rho_inf, periods, steps_per_period):
    system, model, dm, M, w1, phi, tip = beam
    z = phi * (1e-2 * H / abs(phi[tip]))  # tip amplitude H/100: strains ~1e-5, linear
    v = np.zeros_like(z)

    def fun(zz, t):
        return system(zz, {})

    ga = GeneralizedAlpha(rho_inf)
    a = ga.initial_acceleration(fun, M, z)
    T1 = 2 * np.pi / w1
    dt = T1 / steps_per_period
    ts, tips, energy = [0.0], [z[tip]], []

    def total_energy(zz, vv):
        return 0.5 * vv @ (M @ vv) + float(model.strain_energy(dm.expand(zz)))

    energy.append(total_energy(z, v))
    for n in range(periods * steps_per_period):
        z, v, a, res = ga.step(fun, M, z, v, a, n * dt, dt, rtol=1e-10, atol=1e-10)
        assert res.converged
        ts.append((n + 1) * dt)
        tips.append(z[tip])
        energy.append(total_energy(z, v))
    return np.array(ts), np.array(tips), np.array(energy), T1


def _period(t, y):
    s = np.flatnonzero((y[:-1] > 0) & (y[1:] <= 0))  # downward zero crossings
    tc = t[s] - y[s] * (t[s + 1] - t[s]) / (y[s + 1] - y[s])
    return float(np.mean(np.diff(tc)))


def test_free_vibration_period_and_energy_conservation(beam):
    t, y, e, T1 = _run(beam, 1.0, periods=8, steps_per_period=40)
    # trapezoidal period elongation (w dt)^2/12 = 0.2 % at 40 steps/period: 1 % is ample
    assert _period(t, y) == pytest.approx(T1, rel=1e-2)
    # rho_inf = 1 is the trapezoidal rule: energy of the (nearly linear) system is conserved
    drift = np.max(np.abs(e - e[0])) / e[0]
    assert drift < 1e-5, f"energy drift {drift:.2e} over 8 periods"


def test_numerical_dissipation_decays_energy(beam):
    _, _, e1, _ = _run(beam, 1.0, periods=2, steps_per_period=8)
    _, _, e0, _ = _run(beam, 0.5, periods=2, steps_per_period=8)
    # at w dt = 0.785 (8 steps/period) rho_inf = 0.5 damps visibly; rho_inf = 1 keeps the
    # energy up to the small non-conservation of the alpha-rule on the weakly nonlinear system
    assert e0[-1] < 0.9 * e0[0]
    assert abs(e1[-1] - e1[0]) < 1e-3 * e1[0]
    # after the start-up overshoot of generalized-alpha (alpha_m != alpha_f) energy only decays
    assert np.all(np.diff(e0[2:]) <= 1e-9 * e0[0]), "dissipative scheme must not gain energy"


@pytest.mark.parametrize("rho_inf", [0.0, 0.5, 0.8, 1.0])
def test_spectral_radius_at_high_frequency(rho_inf):
    # one DOF at w dt = 1e6: the one-step map (u, v, a) -> (u, v, a)_{n+1} is linear; its
    # spectral radius tends to rho_inf (Chung & Hulbert 1993). The roots at infinity are triple,
    # so at finite w dt they split by ~(w dt)^(-2/3) = 1e-4: tolerance 5e-4
    k, m, dt = 1.0e12, 1.0, 1.0
    M = sp.csr_matrix([[m]])

    def fun(z, t):
        return np.array([k * z[0]]), sp.csr_matrix([[k]]), None

    ga = GeneralizedAlpha(rho_inf)
    A = np.zeros((3, 3))
    scale = np.array([1.0, 1.0 / dt, 1.0 / dt**2])
    for j in range(3):
        x = np.zeros(3)
        x[j] = scale[j]
        z1, v1, a1, _ = ga.step(fun, M, x[:1], x[1:2], x[2:], 0.0, dt, rtol=1e-14)
        A[:, j] = np.array([z1[0], v1[0], a1[0]]) / scale
    radius = np.max(np.abs(np.linalg.eigvals(A)))
    assert radius == pytest.approx(rho_inf, abs=5e-4)


def test_rho_inf_out_of_range():
    with pytest.raises(ValueError, match="rho_inf"):
        GeneralizedAlpha(1.5)


def test_quasi_static_relaxation_carries_the_viscous_state():
    """A block squeezed by the holder and held: the reaction relaxes to the long-term one."""
    from sealehl.materials.viscoelastic import make_viscoelastic
    from sealehl.solid.holder import Holder
    from sealehl.solver.integrators import quasi_static_step
    from sealehl.solver.static import solve_static

    G = 1e6
    base = make_hyperelastic("neo-hooke", C10=G / 2, D1=2 / (20 * G))
    visco = make_viscoelastic(base, g=[0.5], tau=[1.0])
    mesh = rectangle(2e-3, 1e-3, 4, 2)
    dm = DofMap(mesh.n_nodes, fixed=[(mesh.node_sets["bottom"], 0), (mesh.node_sets["bottom"], 1)],
                holder=Holder(mesh.node_sets["held"], "displacement"))
    loads = {"holder_displacement": -2e-5}

    def reaction(system, aux):
        return system.reactions(aux)[1]

    long_sys = SolidSystem(SolidModel(mesh, base), dm)
    r_long = reaction(long_sys, solve_static(long_sys.static_fun(lambda lam: loads),
                                             np.zeros(dm.n_eq), steps=1)[-1].aux)
    system = SolidSystem(SolidModel(mesh, visco), dm)
    state = system.model.init_state()
    z = np.zeros(dm.n_eq)
    t, dt, forces = 0.0, 0.25, []
    for n in range(40):
        step_dt = 0.0 if n == 0 else dt  # the squeeze is applied instantly at t = 0
        res = quasi_static_step(lambda w, tt, s=state, h=step_dt: system(w, loads, s, h), z, t,
                                step_dt)
        assert res.converged
        z, state, t = res.z, res.aux["state"], t + step_dt
        forces.append(reaction(system, res.aux))
    forces = np.abs(forces)
    # instantaneous response stiffer (isochoric part x 1/(1 - g)), then monotone relaxation
    assert forces[0] > 1.3 * abs(r_long)
    assert np.all(np.diff(forces) < 0)
    # after 10 tau the Prony term has decayed to e^-10: long-term reaction within 1e-3
    assert forces[-1] == pytest.approx(abs(r_long), rel=1e-3)
