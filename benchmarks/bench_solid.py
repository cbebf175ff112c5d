"""Cost of one Newton iteration of the FE solid on the paper-size O-ring mesh.

    MKL_NUM_THREADS=1 .venv/bin/python benchmarks/bench_solid.py

Mesh: the 5 mm O-ring cord, 14 um at the contact (sealehl.geometry.oring_mesh defaults, about
5800 quads). Paper Mooney-Rivlin, F-bar, plane strain, displacement holder, hard-wall contact on
the film nodes. Prints medians of: assembly of r and K (jit, to CSR), SuperLU (default and tuned
options), pardiso factorisation with reused analysis (if pypardiso imports), back-substitution;
compare with DESIGN.md section 6 (23 ms assembly, 106/57 ms SuperLU default/tuned, 18 ms pardiso,
2.4 ms back-substitution).
"""

from __future__ import annotations

import os
import time

os.environ.setdefault("MKL_NUM_THREADS", "1")

import numpy as np
import scipy.sparse.linalg as spla

from sealehl._jax import jnp
from sealehl.geometry.oring import oring_mesh
from sealehl.interface import RigidContact, RigidRod, default_hard_wall
from sealehl.materials.hyperelastic import make_hyperelastic
from sealehl.solid.holder import DofMap, Holder
from sealehl.solid.kinematics import det3
from sealehl.solid.model import SolidModel
from sealehl.solid.system import SolidSystem
from sealehl.solver.linear import SparseLU, pardiso_available

C10, C01, D1 = -0.0416e6, 1.62e6, 0.0257e-6


def median_time(fn, repeat=7):
    fn()
    ts = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        fn()
        ts.append(time.perf_counter() - t0)
    return float(np.median(ts))


def psi_cofactor(F):
    """The same Mooney-Rivlin energy with a cofactor determinant (no LU in the AD graph)."""
    C = F.T @ F
    J = det3(F)
    i1 = jnp.trace(C)
    i2 = 0.5 * (i1**2 - jnp.trace(C @ C))
    return (C10 * (J ** (-2 / 3) * i1 - 3) + C01 * (J ** (-4 / 3) * i2 - 3)
            + (J - 1) ** 2 / D1)


def main():
    t0 = time.perf_counter()
    mesh = oring_mesh(5e-3)
    print(f"mesh: {mesh.n_cells} quads, {mesh.n_nodes} nodes ({time.perf_counter() - t0:.1f} s)")
    mat = make_hyperelastic("mooney-rivlin", C10=C10, C01=C01, D1=D1)
    E = 3 * mat.small_strain_shear_modulus
    for label, law, fbar in [("materials.mooney_rivlin, F-bar", mat, True),
                             ("materials.mooney_rivlin, plain Q1", mat, False),
                             ("cofactor-det Mooney-Rivlin, F-bar", psi_cofactor, True)]:
        model = SolidModel(mesh, law, width=0.04, fbar=fbar)
        dm = DofMap(mesh.n_nodes, holder=Holder(mesh.node_sets["held"], "displacement"))
        contact = RigidContact(mesh.node_sets["film"], RigidRod(),
                               default_hard_wall(E, 14e-6), width=0.04)
        system = SolidSystem(model, dm, contact=contact)
        u0 = np.zeros((mesh.n_nodes, 2))
        u0[:, 1] = -2e-6
        z = dm.restrict(u0)
        loads = {"holder_displacement": -2e-6}
        t0 = time.perf_counter()
        r, K, _ = system(z, loads)
        jit = time.perf_counter() - t0
        t_asm = median_time(lambda s=system, z=z, loads=loads: s(z, loads))
        print(f"[{label}] DOFs {dm.n_eq}, nnz {K.nnz}: JIT {jit:.1f} s, "
              f"assembly r+K {1e3 * t_asm:.1f} ms")
    Kc = K.tocsc()
    t_def = median_time(lambda: spla.splu(Kc), repeat=3)
    lu = SparseLU("superlu")
    t_tuned = median_time(lambda: lu.factor(K), repeat=3)
    t_bs = median_time(lambda: lu.solve(r))
    print(f"SuperLU default {1e3 * t_def:.0f} ms, tuned {1e3 * t_tuned:.0f} ms, "
          f"back-substitution {1e3 * t_bs:.1f} ms")
    if pardiso_available():
        pl = SparseLU("pardiso")
        pl.factor(K)
        t_p = median_time(lambda: pl.factor(K), repeat=5)
        t_pbs = median_time(lambda: pl.solve(r))
        err = np.linalg.norm(K @ pl.solve(r) - r) / np.linalg.norm(r)
        print(f"pardiso numeric factor (analysis reused) {1e3 * t_p:.0f} ms, "
              f"back-substitution {1e3 * t_pbs:.1f} ms, rel. residual {err:.1e}")
    print(f"one Newton iteration (last law): assembly + tuned SuperLU = "
          f"{1e3 * (t_asm + t_tuned + t_bs):.0f} ms")


if __name__ == "__main__":
    main()
