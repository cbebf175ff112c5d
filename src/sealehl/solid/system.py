"""The solid's reduced Newton system: elements + holder + edge pressure + contact forces.

Residual (reduced by the :class:`~sealehl.solid.holder.DofMap`)::

    r(z) = T^T [ f_int(u) - f_pressure(u) - f_contact(u) - f_nodal ] + N e_holder,
    u = T z + u_p

``N`` (``normal_force``) is the holder load pressing the seal towards the rod (-y), applied to the
holder equation (force mode). In displacement mode the holder equation is replaced by the
constraint ``K_hh (v - v_p) = 0`` (``v_p`` = ``holder_displacement``, negative towards the rod). ``K = dr/dz`` is assembled into one fixed CSR pattern whose groups
are: elements (E, 8x8), pressure edges (M, 4x4), contact (n, 2x6). The lead's coupled model can
build its own pattern from the same groups plus film blocks and reuse :meth:`contributions`.

``loads`` is a dict of scalars/arrays: ``normal_force`` [N], ``holder_displacement`` [m],
``pressure`` [Pa] (on ``pressure_edges``), ``s_rod`` [m] (rod displacement, for friction),
``nodal`` (N, 2) [N] dead nodal forces, ``sliding_speed`` (n, 2) the coefficients (c0, c1) of
each contact node's sliding speed |c0 + c1 x| [m/s] for a speed-dependent asperity law
(:class:`~sealehl.interface.asperity.RigidContact`), ``wall_shift`` (W,) [m] the shift of each
rigid wall along its normal (``walls``, :class:`~sealehl.solid.walls.RigidWalls`: a gland's
groove and rod, a group of edge blocks (M, 4x4)). Missing keys are zero.

The contact is any object with the :class:`NodalContact` methods (the seal–rod one is
:class:`sealehl.interface.asperity.RigidContact`); the solid knows nothing else of it.
"""

from __future__ import annotations

from functools import partial
from typing import Protocol

import numpy as np

from .._jax import jax, jnp
from .assembly import scatter_vector
from .holder import DofMap
from .loads import edge_pressure_blocks
from .model import SolidModel
from .walls import RigidWalls

LOAD_KEYS = ("normal_force", "holder_displacement", "pressure", "s_rod", "nodal",
             "sliding_speed", "wall_shift")


class NodalContact(Protocol):
    """What :class:`SolidSystem` needs of a contact acting on a set of nodes."""

    #: the contact nodes (n,), in the order of the blocks' rows
    nodes: np.ndarray

    def groups(self, dofmap: DofMap) -> tuple[np.ndarray, np.ndarray]:
        """(rows (n, 2), cols (n, k)) equation numbers of the contact blocks."""
        ...

    def blocks(self, u, X, state, s_rod):
        """(f (n, 2) forces on the nodes, K (n, 2, k) their derivatives by the positions of
        the ``cols`` of :meth:`groups`, new state, contact pressure (n,)) (pure JAX)."""
        ...


class SolidSystem:
    """Assembles r and K of the solid with its supports, loads and contact (see module doc)."""

    def __init__(self, model: SolidModel, dofmap: DofMap, *, contact: NodalContact | None = None,
                 pressure_edges: np.ndarray | None = None, walls: RigidWalls | None = None):
        self.model = model
        self.dofmap = dofmap
        self.contact = contact
        self.walls = walls
        self.pressure_edges = None if pressure_edges is None else np.asarray(pressure_edges)
        extra = []
        if self.pressure_edges is not None:
            e = dofmap.node_eqs(self.pressure_edges).reshape(-1, 4)
            extra.append((e, e))
        if contact is not None:
            extra.append(contact.groups(dofmap))
        if walls is not None:
            extra.append(walls.groups(dofmap))
        self.pattern = model.pattern(dofmap, extra)
        self._hold_disp = dofmap.holder is not None and dofmap.holder.mode == "displacement"
        if self._hold_disp:
            h = dofmap.holder_eq
            pt = self.pattern
            row = np.zeros(pt.nnz, dtype=bool)
            row[pt.indptr[h]:pt.indptr[h + 1]] = True
            self._row_h = jnp.asarray(row)
            self._slot_hh = int(pt.indptr[h] + np.flatnonzero(
                pt.indices[pt.indptr[h]:pt.indptr[h + 1]] == h)[0])
        self._run = jax.jit(self._assemble)
        self._run_residual = jax.jit(partial(self._assemble, tangent=False))
        self._history = jax.jit(model.history)
        self._frozen_key = None
        self._mass = None

    def _loads(self, loads):
        bad = [k for k in loads if k not in LOAD_KEYS]
        if bad:
            raise ValueError(f"unknown load {bad[0]!r}; allowed: {', '.join(LOAD_KEYS)}")
        out = {k: jnp.asarray(loads.get(k, 0.0), dtype=float) for k in LOAD_KEYS
               if k not in ("nodal", "sliding_speed", "wall_shift")}
        out["nodal"] = jnp.asarray(loads.get("nodal", np.zeros((self.model.n_nodes, 2))))
        # one shape whether given or not (a change of shape would recompile the assembly)
        n_c = 0 if self.contact is None else len(self.contact.nodes)
        out["sliding_speed"] = jnp.broadcast_to(
            jnp.asarray(loads.get("sliding_speed", 0.0), dtype=float), (n_c, 2))
        n_w = 0 if self.walls is None else len(self.walls.walls)
        out["wall_shift"] = jnp.broadcast_to(
            jnp.asarray(loads.get("wall_shift", 0.0), dtype=float), (n_w,))
        return out

    def contributions(self, u, loads, frozen=None, dt=0.0, cstate=None, *, tangent=True):
        """Full-size residual r_full (2N,) = f_int - f_ext, the blocks per group and the aux.

        Pure JAX (call inside jit). ``frozen``: the material's data for the step
        (:meth:`SolidModel.history` of the old state and dt). Blocks are derivatives w.r.t.
        nodal positions/displacements; with ``tangent=False`` no element tangent is formed (the
        blocks are then None; the contact's and the edge pressure's are left to the compiler
        to drop).
        """
        m = self.model
        n = 2 * m.n_nodes
        fe, Ke = m.element_terms(u, frozen, dt, tangent=tangent)
        r = scatter_vector(n, m._elem_dofs_full(), fe) - jnp.ravel(loads["nodal"])
        vals = [Ke]
        aux = {"force_scale": jnp.linalg.norm(fe)}
        x = m.positions(u)
        if self.pressure_edges is not None:
            ed = jnp.asarray(self.pressure_edges)
            fp, Kp = edge_pressure_blocks(x[ed], loads["pressure"], axisymmetric=m.axisymmetric,
                                          width=m.width)
            dofs = jnp.stack([2 * ed, 2 * ed + 1], axis=-1).reshape(-1, 4)
            r = r - scatter_vector(n, dofs, fp)
            vals.append(-Kp)
        if self.contact is not None:
            fc, Kc, cs_new, pc = self.contact.blocks(u, m.X, cstate, loads["s_rod"],
                                                     loads["sliding_speed"])
            cn = jnp.asarray(self.contact.nodes)
            dofs = jnp.stack([2 * cn, 2 * cn + 1], axis=-1)
            r = r - scatter_vector(n, dofs, fc)
            vals.append(-Kc)
            aux.update(contact_state=cs_new, contact_pressure=pc, contact_force=fc)
        if self.walls is not None:
            ed = jnp.asarray(self.walls.edges)
            fw, Kw, per_wall = self.walls.blocks(x[ed], loads["wall_shift"])
            dofs = jnp.stack([2 * ed, 2 * ed + 1], axis=-1).reshape(-1, 4)
            r = r - scatter_vector(n, dofs, fw)
            vals.append(-Kw)
            aux.update(wall_forces=per_wall)
        return r, vals, aux

    def _assemble(self, z, loads, frozen, dt, cstate, tangent=True):
        dm = self.dofmap
        u = dm.expand(z, dm.prescribed())
        r_full, vals, aux = self.contributions(u, loads, frozen, dt, cstate, tangent=tangent)
        r = dm.reduce(r_full)
        data = None if vals[0] is None else self.pattern.assemble(vals)
        h = dm.holder_eq
        if self._hold_disp:
            # constraint row: K_hh (v - v_p) = 0 (K_hh keeps the row's scale; it needs the
            # tangent, so this mode has no residual-only evaluation, see evaluate)
            khh = data[self._slot_hh]
            r = r.at[h].set(khh * (z[h] - loads["holder_displacement"]))
            data = jnp.where(self._row_h, 0.0, data).at[self._slot_hh].set(khh)
        elif h >= 0:
            r = r.at[h].add(loads["normal_force"])
        aux.update(u=u, r_full=r_full)
        return r, data, aux

    def evaluate(self, z, loads: dict, state=None, dt=0.0, cstate=None, *, tangent=True,
                 new_state=True):
        """(r (n_eq,), the values of K in :attr:`pattern` (nnz,), aux) at reduced unknowns z
        (r and the values as numpy arrays) for a step of ``dt`` from the material ``state``.
        ``tangent=False``: the values are None and no tangent is formed (a residual-only
        program, a fraction of the cost), except under a displaced holder, whose constraint row
        is scaled by the tangent's K_hh. ``new_state``: also the material state at z
        (``aux["state"]``); a Newton loop that takes it only from its converged iterate passes
        False and calls :meth:`SolidModel.advance_state` once. The material's step data is
        formed once for each (state, dt) and reused by the calls that follow with the same."""
        run = self._run if tangent or self._hold_disp else self._run_residual
        # dt as a strong float64: a Python float is weakly typed, and a switch between the two
        # retraces and recompiles the whole assembly (seconds)
        dt = jnp.asarray(dt, dtype=float)
        r, data, aux = run(jnp.asarray(z), self._loads(loads), self._frozen(state, dt), dt,
                           cstate)
        if new_state:
            aux = {**aux, "state": self.model.advance_state(aux["u"], state, dt)}
        return np.asarray(r), (np.asarray(data) if tangent else None), aux

    def _frozen(self, state, dt):
        """:meth:`SolidModel.history` of (state, dt), kept for the next call with the same
        (identified by its arrays, which JAX never changes in place, and the value of dt)."""
        leaves = jax.tree_util.tree_leaves(state)
        key = (tuple(id(a) for a in leaves), float(dt))
        if self._frozen_key is None or self._frozen_key[0] != key:
            # the leaves are held with the key, so that their ids are not reused meanwhile
            self._frozen_key = (key, leaves, self._history(state, dt))
        return self._frozen_key[2]

    def __call__(self, z, loads: dict, state=None, dt=0.0, cstate=None):
        """(r (n_eq,) numpy, K csr, aux) at reduced unknowns z."""
        r, data, aux = self.evaluate(z, loads, state, dt, cstate)
        return r, self.pattern.csr(data), aux

    def static_fun(self, loads_of_lambda, state=None, dt=0.0, cstate=None):
        """``fun(z, lam)`` for :func:`~sealehl.solver.static.solve_static`; loads_of_lambda(lam)."""
        return lambda z, lam: self(z, loads_of_lambda(lam), state, dt, cstate)

    def mass(self):
        """Reduced consistent mass matrix T^T M T (csr, same pattern as K)."""
        if self._mass is None:
            Me = jnp.asarray(self.model.mass_blocks())
            vals = [Me] + [None] * (len(self.pattern.shapes) - 1)
            self._mass = self.pattern.csr(self.pattern.assemble(vals))
        return self._mass

    def reactions(self, aux) -> tuple[float, float]:
        """Holder reaction (R_x, R_y) [N] on the seal from an aux of a converged state."""
        return self.dofmap.holder_reaction(aux["r_full"])
