"""Verification of the coupled seal model in full-film EHL: smooth rod, steady sliding, small load.

The rig's O-ring cord (R = 2.5 mm, NBR small-strain E = 9.34 MPa, nu = 0.48) pressed with 2 N on
40 mm (w = 50 N/m: Hertz half-width b = 0.114 mm = 0.046 R, peak 0.28 MPa) onto a smooth rod,
frictionless, quasi-static, with the stationary film (``film.transient = false``): each step at
constant rod speed solves the steady soft-EHL problem. Three speed plateaus (1, 3, 10 mm/s) in one
run, stepped at chosen times through the case's model (:func:`steady_films`: the first speed is
reached by a geometric ramp out of the dry mount); at the end of each plateau the film is
compared with

- Moes' central-film formula (:mod:`sealehl.film.ehl_formulas`, isoviscous, L = 0), h at x = 0;
- the minimum film of the half-space solution (:func:`sealehl.film.ehl_line.solve_isoviscous_line`,
  Moes' formula has no minimum film);
- the speed exponent of h_c (Moes: 0.6 in the elastic limit, 0.60-0.62 at these M).

Derivation and the measured table: docs/theory/ehl.md.
"""

from __future__ import annotations

import tomllib

import numpy as np

from . import Check, verification_case

#: The setup (SI): load on the rig's 40 mm cord, speeds, film-zone node spacing (b/23).
SETUP = {"normal_force": 2.0, "speeds": (1e-3, 3e-3, 1e-2), "contact_element_size": 5e-6}


#: Ramp to the first speed: step ends as fractions of the ramp (geometric: a continuation in
#: speed from the dry mount, where the film is still nm thin, to the EHL film).
FIRST_RAMP = (0.04, 0.08, 0.16, 0.32, 0.64, 1.0)
RAMP, PLATEAU = 0.025, 0.05  # s: ramp to each speed, hold at it (two steps)


def moes_case(speeds=SETUP["speeds"], contact_element_size=SETUP["contact_element_size"],
              normal_force=SETUP["normal_force"]) -> dict:
    """The case dictionary: the bundled rig with a smooth rod, no friction, quasi-static, the
    stationary film; the rod ramps to each speed in RAMP and holds it for PLATEAU."""
    from ..case import bundled_case_path

    data = tomllib.loads(bundled_case_path("test_rig.toml").read_text())
    data["title"] = "smooth steady sliding vs Moes (issue 6)"
    # fine film arc over +-3 b; a coarse far field (growth 0.2) keeps the solid small
    data["geometry"].update(contact_element_size=contact_element_size,
                            contact_half_width=3.5e-4, element_size=5e-4, growth=0.2)
    data["rod"] = {"roughness": "smooth"}
    data.pop("contact", None)
    data["friction"] = {"model": "none"}
    data["film"] = {"transient": False, "relative_velocity": "contact-mean",
                    "cavitation": "mass-conserving"}
    # a stationary film at rest has p = p_cav everywhere and an undetermined fluid fraction:
    # mount dry, the first sliding steps build the film
    data["load"] = {"normal_force": normal_force, "mount_film": False, "mount_steps": 8}
    data["dynamics"] = {"inertia": False}
    points, t = [[0.0, 0.0]], 0.0
    for v in speeds:
        points += [[t + RAMP, v], [t + RAMP + PLATEAU, v]]
        t += RAMP + PLATEAU
    data["motion"] = {"points": points}
    data["output"] = {"plots": False}
    data["solver"].update(tolerance=1e-8, max_iterations=30)
    return data


def step_times(n_speeds: int) -> tuple[list[float], list[int]]:
    """The step end times, and the indices of the plateau ends (where the film is steady)."""
    times, ends, t = [], [], 0.0
    for k in range(n_speeds):
        times += [t + f * RAMP for f in (FIRST_RAMP if k == 0 else (1.0,))]
        times += [t + RAMP + 0.5 * PLATEAU, t + RAMP + PLATEAU]
        t += RAMP + PLATEAU
        ends.append(len(times) - 1)
    return times, ends


def _advance(model, state, t_old, t_new, depth=0):
    """model.step, halving the step on a convergence failure (up to 4 times)."""
    from ..errors import ConvergenceError

    try:
        return model.step(state, t_old, t_new)[0]
    except ConvergenceError:
        if depth >= 4:
            raise
        t_mid = 0.5 * (t_old + t_new)
        return _advance(model, _advance(model, state, t_old, t_mid, depth + 1), t_mid, t_new,
                        depth + 1)


def steady_films(speeds=SETUP["speeds"], contact_element_size=SETUP["contact_element_size"],
                 normal_force=SETUP["normal_force"]):
    """Run the case through its model (steps of :func:`step_times`) and return the case and
    the converged states at the plateau ends (steady films at each speed)."""
    from ..build import build_model
    from ..case import case_from_dict

    case = case_from_dict(moes_case(speeds, contact_element_size, normal_force))
    model = build_model(case)
    state = model.initial_state()
    times, ends = step_times(len(speeds))
    t, steady = 0.0, []
    for k, t_new in enumerate(times):
        state = _advance(model, state, t, t_new)
        t = t_new
        if k in ends:
            steady.append(state)
    return case, steady


def moes_table(speeds=SETUP["speeds"], contact_element_size=SETUP["contact_element_size"],
               normal_force=SETUP["normal_force"]) -> list[dict]:
    """One row per speed: simulated films [m] and the references (Moes, half-space)."""
    from ..build.material import material_for_case
    from ..film.ehl_formulas import moes_central_film, moes_groups, reduced_modulus
    from ..film.ehl_line import solve_isoviscous_line
    from ..materials import small_strain_moduli

    case, states = steady_films(speeds, contact_element_size, normal_force)
    _, _, E, nu = small_strain_moduli(material_for_case(case.material))
    Ep = reduced_modulus(E, nu)  # rigid rod: 2 E / (1 - nu^2)
    R, w, eta = case.geometry.diameter / 2, normal_force / case.geometry.width, case.lubricant.eta
    rows = []
    for u, st in zip(speeds, states, strict=True):
        x, h = st.profiles["x"], st.profiles["film_thickness"]
        g = moes_groups(w, R, Ep, eta, u)
        hs = solve_isoviscous_line(g["M"])
        rows.append({"speed": u, "M": g["M"], "h_c": float(np.interp(0.0, x, h)),
                     "h_c_moes": moes_central_film(w, R, Ep, eta, u),
                     "h_c_halfspace": hs["H_c"] * g["h_ref"], "h_min": float(h.min()),
                     "h_min_halfspace": hs["H_min"] * g["h_ref"],
                     "fluid_load": st.outputs["normal_force_fluid"],
                     "solid_load": st.outputs["normal_force_solid"],
                     "seal_velocity": st.outputs["seal_velocity"]})
    return rows


def transient_film(speed: float = 1e-2, duration: float = 0.4,
                   contact_element_size=SETUP["contact_element_size"],
                   normal_force=SETUP["normal_force"]):
    """The same seal with the default transient film (``film.transient = true``, oil squeezed
    while mounting), the rod ramped to ``speed`` in RAMP and held, through
    :func:`sealehl.simulate` with its adaptive steps; returns the Dataset (snapshots every
    0.1 s). At the end the film should be the stationary one of :func:`steady_films`."""
    from ..case import case_from_dict
    from ..simulation import simulate

    data = moes_case((speed,), contact_element_size, normal_force)
    data["film"]["transient"] = True
    data["load"]["mount_film"] = True
    data["motion"] = {"points": [[0.0, 0.0], [RAMP, speed], [duration, speed]]}
    data["output"] = {"snapshots": list(np.arange(0.1, duration + 1e-9, 0.1)), "plots": False}
    data["solver"].update(dt_initial=1e-3, dt_max=0.02, dt_min=1e-7)
    return simulate(case_from_dict(data))


def speed_exponent(speeds, films) -> float:
    """Least-squares slope of ln h against ln u."""
    return float(np.polyfit(np.log(speeds), np.log(films), 1)[0])


@verification_case("moes_line_contact")
def moes_line_contact() -> list[Check]:
    """Smooth steady sliding, small load: h_c vs Moes, h_min vs the half-space solution (15 %),
    and the speed exponent of h_c (0.6 +- 0.1)."""
    rows = moes_table()
    checks = []
    for r in rows:
        v = f"{r['speed'] * 1e3:g} mm/s (M = {r['M']:.3g})"
        checks.append(Check(f"moes_line_contact v={v}: h_c / h_c,Moes", r["h_c"] / r["h_c_moes"],
                            1.0, 0.15, description=f"h_c = {r['h_c'] * 1e9:.1f} nm, Moes "
                            f"{r['h_c_moes'] * 1e9:.1f} nm"))
        checks.append(Check(f"moes_line_contact v={v}: h_min / h_min,half-space",
                            r["h_min"] / r["h_min_halfspace"], 1.0, 0.15,
                            description=f"h_min = {r['h_min'] * 1e9:.1f} nm, half-space "
                            f"{r['h_min_halfspace'] * 1e9:.1f} nm"))
    u = [r["speed"] for r in rows]
    checks.append(Check("moes_line_contact: speed exponent of h_c", speed_exponent(
        u, [r["h_c"] for r in rows]), 0.6, 0.1, description="Moes elastic limit 0.6; "
        f"{u[0] * 1e3:g}-{u[-1] * 1e3:g} mm/s"))
    return checks
