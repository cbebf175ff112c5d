"""The contact of a case: the rod spectrum, the rubber's contact modulus and the Persson table.

- :func:`psd_for_case` — the rod spectrum selected by ``[rod]`` (bundled, model, CSV, scan)
- :func:`contact_modulus_for_case` — E* = E/(1 − ν²) of the rubber from ``[material]`` /
  ``[contact]``
- :func:`contact_table_for_case` — the cached Persson table
  (:class:`~sealehl.contact.laws.ContactTable`)
- :func:`sliding_contact_for_case` — the speed-dependent table of ``modulus_source =
  "sliding"`` (:class:`~sealehl.contact.sliding.SlidingContactTable`)
- :func:`friction_curve_for_case` — Persson's viscoelastic μ(v) with the material's Prony series
- :func:`read_psd_csv`, :func:`read_profile_psd` — spectra from table files (read by
  :mod:`sealehl.io.tables`) or topography files

Relative file names in ``[rod]`` are resolved against ``base_dir`` when given, else the working
directory (:func:`sealehl.case.load_case` has already made the names in a case file absolute,
from the case file's folder).

The two tables are kept on disk between runs (:func:`sealehl.table_cache.table_store`:
``$SEALEHL_TABLE_CACHE``, by default ``~/.cache/sealehl/tables``; empty: off).
"""

from __future__ import annotations

import math
from importlib import resources
from pathlib import Path

import numpy as np

from ..case import Contact, Rod, resolve_input_file
from ..contact import psd as _psd
from ..contact import surfaces as _surfaces
from ..contact.laws import ContactTable, NoContact
from ..contact.persson import effective_modulus
from ..contact.rubber_friction import friction_coefficient
from ..contact.table_arrays import persson_contact_table
from ..errors import CaseError
from ..io.tables import check_file_name, read_table
from ..materials.hyperelastic import moduli_from_G_K, small_strain_moduli
from ..table_cache import table_store
from .material import material_for_case

__all__ = [
    "GROUND_STEEL_FILE",
    "SLIDING_SPEED_FLOOR",
    "contact_modulus_for_case",
    "contact_table_for_case",
    "friction_curve_for_case",
    "ground_steel_psd",
    "psd_for_case",
    "read_profile_psd",
    "read_psd_csv",
    "sliding_contact_for_case",
]

GROUND_STEEL_FILE = "rod_psd_ground_steel.csv"


def _read_numeric_csv(path: Path, field: str, ncols: int) -> np.ndarray:
    """The first ``ncols`` columns of a numeric table (:func:`sealehl.io.tables.read_table`)."""
    return read_table(path, field, ncols, min_rows=3)


#: Bounds of a PSD table: wavenumbers [rad/m] (1 km to 0.1 nm wavelengths and beyond) and C.
PSD_Q_RANGE = (1e-3, 1e12)
PSD_C_RANGE = (1e-80, 1.0)


def read_psd_csv(path: str | Path, convention: str = "persson",
                 field: str = "rod.psd_file") -> _psd.PSD:
    """Read a (q [rad/m], C [m^4]) CSV; ``convention="surface-topography"`` divides C by (2π)²."""
    path = Path(path)
    data = _read_numeric_csv(path, field, 2)
    q, C = data[:, 0], data[:, 1]
    if np.any(q <= 0) or np.any(C <= 0):
        raise CaseError(f"{field}: {path.name}: q and C must be positive")
    for values, what, (lo, hi) in ((q, "wavenumbers q [rad/m]", PSD_Q_RANGE),
                                   (C, "PSD values C [m^4]", PSD_C_RANGE)):
        if np.any(values < lo) or np.any(values > hi):
            raise CaseError(f"{field}: {path.name}: {what} must lie in {lo:g} .. {hi:g}, got "
                            f"{values.min():.3g} .. {values.max():.3g}")
    lq = np.sort(np.log(q))
    if np.any(np.diff(lq) < 1e-9):
        raise CaseError(f"{field}: {path.name}: two wavenumbers q are equal or less than 1e-9 "
                        "apart relatively; each q may appear once")
    if convention == "surface-topography":
        C = C / (2 * math.pi) ** 2
    elif convention != "persson":
        raise CaseError(f"rod.psd_convention = {convention!r}: allowed: 'persson', "
                        "'surface-topography'")
    try:
        return _psd.from_table(q, C, source=f"{path.name} ({convention} convention)")
    except ValueError as exc:
        raise CaseError(f"{field}: {path.name}: {exc}") from None


def read_profile_psd(path: str | Path, field: str = "rod.profile_file") -> _psd.PSD:
    """2D PSD from a measured surface: a line scan (CSV x, z in m → C_1D → inverse Abel) or any
    topography file SurfaceTopography reads (a line scan likewise, a 2D map directly)."""
    path = Path(path)
    check_file_name(path, field)
    suffix = path.suffix.lower()
    if suffix == ".csv" or (suffix in (".txt", ".dat") and _looks_like_xz(path, field)):
        return _line_scan_psd(path, field)
    try:
        from SurfaceTopography import read_topography
    except ImportError:
        raise CaseError(
            f"{field} = {str(path)!r}: reading topography files needs SurfaceTopography "
            "(pip install 'sealehl[roughness]'), or give a two-column x,z CSV in metres"
        ) from None
    try:
        topo = read_topography(str(path))
    except Exception as exc:  # noqa: BLE001  (the readers raise many types)
        raise CaseError(f"{field}: cannot read {path.name} with SurfaceTopography ({exc})") from None
    topo = topo.to_unit("m").detrend("height")
    if topo.dim == 1:
        q, c_st = topo.power_spectrum_from_profile(nb_points_per_decade=10)
        ok = np.isfinite(c_st) & (c_st > 0) & (q > 0)
        return _psd.psd_1d_to_2d(q[ok], c_st[ok] / (2 * math.pi),
                                 source=f"{path.name} (line scan, 1D -> 2D)")
    q, c_st = topo.power_spectrum_from_area(nb_points_per_decade=10)
    ok = np.isfinite(c_st) & (c_st > 0) & (q > 0)
    return _psd.from_table(q[ok], c_st[ok] / (2 * math.pi) ** 2, source=f"{path.name} (2D map)")


def _looks_like_xz(path: Path, field: str = "rod.profile_file") -> bool:
    """Whether a .txt/.dat file is a numeric x,z table (else SurfaceTopography reads it)."""
    try:
        return _read_numeric_csv(path, field, 2).shape[1] == 2
    except CaseError:
        return False


#: Bounds of a line scan [m]: heights, and the smallest and largest point spacing.
PROFILE_MAX_HEIGHT = 1.0
PROFILE_DX_RANGE = (1e-12, 1.0)
#: A line scan whose rms height (after removing the mean and tilt) is below this is flat [m].
PROFILE_MIN_RMS = 1e-15


def _line_scan_psd(path: Path, field: str) -> _psd.PSD:
    """2D PSD of an x,z line scan in metres (a CSV table; uniform x; at least 16 points)."""
    xz = read_table(path, field, 2, min_rows=16, increasing=0, increasing_label="x")
    x, z = xz[:, 0], xz[:, 1]
    if np.max(np.abs(z)) > PROFILE_MAX_HEIGHT:
        raise CaseError(f"{field}: {path.name}: heights z up to {np.max(np.abs(z)):.3g} m; "
                        f"allowed |z| <= {PROFILE_MAX_HEIGHT:g} m (the columns are x, z in "
                        "metres)")
    dx = (x[-1] - x[0]) / (x.size - 1)
    lo, hi = PROFILE_DX_RANGE
    if not lo <= dx <= hi:
        raise CaseError(f"{field}: {path.name}: point spacing dx = {dx:.3g} m; allowed "
                        f"{lo:g} .. {hi:g} m (the columns are x, z in metres)")
    flat = (f"{field}: {path.name}: the profile has no roughness to speak of: the heights are "
            "constant or a straight line (after removing the mean and tilt, rms {:.3g} m)")
    rough = float(np.sqrt(np.mean((z - np.polyval(np.polyfit(x, z, 1), x)) ** 2)))
    if rough <= max(PROFILE_MIN_RMS, 1e-9 * float(np.max(np.abs(z)))):
        raise CaseError(flat.format(rough))
    try:
        q, c1 = _surfaces.psd_from_profile(x, z)
    except ValueError as exc:
        raise CaseError(f"{field}: {path.name}: {exc}") from None
    ok = np.isfinite(c1) & (c1 > 0.0)
    if np.count_nonzero(ok) < 3:
        raise CaseError(flat.format(rough) + f"; its spectrum has {np.count_nonzero(ok)} "
                        "positive bins, at least 3 needed")
    if not ok.all():  # a bin that is exactly zero (a pure tone, a quantized scan): drop it
        q, c1 = q[ok], c1[ok]
    try:
        return _psd.psd_1d_to_2d(q, c1, source=f"{path.name} (line scan, 1D -> 2D)")
    except ValueError as exc:
        raise CaseError(f"{field}: {path.name}: no usable spectrum from this profile "
                        f"({exc})") from None


def ground_steel_psd() -> _psd.PSD:
    """The bundled, ASSUMED ground-steel rod spectrum (``data/rod_psd_ground_steel.csv``)."""
    path = Path(str(resources.files("sealehl") / "data" / GROUND_STEEL_FILE))
    psd = read_psd_csv(path, field="rod.roughness")
    return _psd.PSD(psd.q, psd.C, "ground-steel (assumed: H = 0.8, rms 0.25 um, Ra ~ 0.2 um)")


def psd_for_case(case, base_dir: str | Path | None = None) -> _psd.PSD | None:
    """The rod spectrum of a case (``None`` for a smooth rod). ``[rod]`` absent: ground-steel."""
    rod = case.rod if case.rod is not None else Rod()
    kind = rod.roughness
    if kind == "smooth":
        return None
    if kind == "ground-steel":
        return ground_steel_psd()
    if kind == "self-affine":
        qr = rod.q_roll_off if rod.q_roll_off is not None else rod.q0
        try:
            return _psd.self_affine(rod.hurst, rod.q0, qr, rod.q1, rms_height=rod.rms_height,
                                    C0=rod.C0, source=f"self-affine (H = {rod.hurst})")
        except ValueError as exc:
            raise CaseError(f"[rod]: {exc}") from None
    if kind == "psd-file":
        path = resolve_input_file(rod.psd_file, base_dir, "rod.psd_file")
        return read_psd_csv(path, rod.psd_convention)
    path = resolve_input_file(rod.profile_file, base_dir, "rod.profile_file")
    return read_profile_psd(path)


def contact_modulus_for_case(case) -> tuple[float, str]:
    """(E* [Pa], how it was obtained). E* = E/(1 − ν²) with (E, ν) from G and K = 2/D1:
    relaxed G = 2(C10 + C01), instantaneous G0, or |G*(2πf)| at ``contact.modulus_source = f``.
    """
    contact = case.contact if case.contact is not None else Contact()
    if contact.modulus is not None:
        return contact.modulus, "contact.modulus (given)"
    if case.material is None:
        raise CaseError(
            "contact: the rubber's modulus is needed: add a [material] section (e.g. model = "
            "\"mooney-rivlin\", C10, C01, D1) or give contact.modulus = \"10 MPa\" (E*)"
        )
    source = contact.modulus_source
    mat = material_for_case(case.material)
    G, K, E, nu = small_strain_moduli(mat)
    how = "relaxed (long-term) small-strain modulus of [material]"
    if source == "sliding":
        how += (" at rest; while sliding, each wavenumber q at the frequency q v "
                "(sliding_contact_for_case)")
    elif source != "relaxed" and hasattr(mat, "complex_modulus"):
        if source == "instantaneous":
            G = mat.instantaneous_shear_modulus
            how = "instantaneous (glassy) modulus of [material]"
        else:
            G = float(abs(mat.complex_modulus(2 * math.pi * float(source))))
            how = f"|G*| of [material] at {float(source):g} Hz"
        _, _, E, nu = moduli_from_G_K(G, K)
    elif source != "relaxed":
        how += " (no Prony series, so it does not depend on frequency)"
    return effective_modulus(E, nu), how


def contact_table_for_case(case, base_dir: str | Path | None = None
                           ) -> ContactTable | NoContact:
    """The Persson contact table of a case (cached), or :class:`NoContact` for a smooth rod
    or ``contact.model = "none"``."""
    contact = case.contact if case.contact is not None else Contact()
    if contact.model == "none":
        return NoContact()
    psd = psd_for_case(case, base_dir)
    if psd is None:
        return NoContact()
    E_star, _ = contact_modulus_for_case(case)
    return persson_contact_table(psd, E_star, contact.gamma, contact.form, store=table_store())


#: Sliding-speed table: the slowest speed excites ω τ_max = q1 v τ_max = this (relaxed to
#: ~1e-10 in p), and the top speed is this factor above the motion's top speed (the seal's own
#: motion adds to the rod's); rows per decade of speed.
SLIDING_RELAXED_ARGUMENT = 1e-2
SLIDING_TOP_FACTOR = 2.0
SLIDING_ROWS_PER_DECADE = 4
#: The seal model evaluates the sliding law at sqrt(v² + floor²) [m/s]: smooth where a sticking
#: node's slip rate (an unknown of the step) changes sign. 1e-6 failed in the default case's
#: first steps, 1e-5 and 1e-4 run; at 10 µm/s the default drum's pressure is 1.03–1.06 × the
#: relaxed one (docs/contact.md section 2b).
SLIDING_SPEED_FLOOR = 1e-5


def sliding_contact_for_case(case, max_speed: float, base_dir: str | Path | None = None):
    """The speed-dependent Persson law p_solid(h, v), A/A0(h, v) of ``contact.modulus_source =
    "sliding"`` (:class:`~sealehl.contact.sliding.SlidingContactTable`, cached), tabulated from
    v_min = 1e-2 / (q1 τ_max) to 2 × ``max_speed`` [m/s]; :class:`NoContact` for a smooth rod
    or ``contact.model = "none"``."""
    from ..contact.sliding import plane_strain_modulus, sliding_contact_table  # (JAX: lazy)

    contact = case.contact if case.contact is not None else Contact()
    psd = psd_for_case(case, base_dir)
    if contact.model == "none" or psd is None:
        return NoContact()
    if case.material is None:
        raise CaseError("contact.modulus_source = 'sliding' needs a [material] section with a "
                        "Prony series (e.g. prony = \"nbr70\")")
    mat = material_for_case(case.material)
    if not hasattr(mat, "complex_modulus"):
        raise CaseError(
            f"contact.modulus_source = 'sliding' needs a viscoelastic material: material.prony "
            f"= {case.material.prony!r}; use \"nbr70\" or a [[g, tau], ...] table, or "
            "modulus_source = \"relaxed\""
        )
    K = float(mat.bulk_modulus)

    def modulus(omega):
        return plane_strain_modulus(mat.complex_modulus(omega), K)

    v_min = SLIDING_RELAXED_ARGUMENT / (psd.q1 * float(np.max(mat.tau)))
    v_max = max(SLIDING_TOP_FACTOR * float(max_speed), 1e3 * v_min)
    key = repr((np.asarray(mat.g).tolist(), np.asarray(mat.tau).tolist(),
                mat.long_term_shear_modulus, K))
    return sliding_contact_table(psd, modulus, v_min, v_max, SLIDING_ROWS_PER_DECADE,
                                 contact.gamma, contact.form, key=key, store=table_store())


def friction_curve_for_case(case, velocity: np.ndarray, pressure: float,
                            base_dir: str | Path | None = None) -> np.ndarray:
    """Persson's viscoelastic μ(v) [-] for the case's rod and rubber (needs a Prony series)."""
    contact = case.contact if case.contact is not None else Contact()
    psd = psd_for_case(case, base_dir)
    if psd is None:
        return np.zeros_like(np.asarray(velocity, float))
    if case.material is None:
        raise CaseError("rubber friction needs a [material] section with a Prony series")
    mat = material_for_case(case.material)
    if not hasattr(mat, "tensile_complex_modulus"):
        raise CaseError(
            f"rubber friction needs a viscoelastic material: material.prony = "
            f"{case.material.prony!r}; use \"nbr70\" or a [[g, tau], ...] table"
        )
    nu = mat.small_strain_moduli()[3]
    return friction_coefficient(psd, velocity, pressure, mat.tensile_complex_modulus,
                                poisson_ratio=min(nu, 0.5), gamma=contact.gamma)
