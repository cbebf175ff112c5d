"""One point of a Stribeck curve: a seal case at a constant rod speed, run to a steady state.

:func:`constant_speed_case` turns a case into the point's case (the rod at one constant speed
from t = 0, quasi-static); :class:`SteadyRun` runs it (a picklable ``Case -> Dataset``, the
``compute`` of a study's points) until the :class:`SteadyCriterion` holds.

**How the steady state is reached.** The point runs the case's own coupled model (its film
with the storage term, its cavitation, contact and friction laws) from the mounted and rested
state with the rod at the constant speed, by backward-Euler steps that grow geometrically in
sliding distance (x1.5 after each easy Newton solve) from ``first_step`` (0.05) to
``max_step`` (20) contact widths. Backward Euler is L-stable and its fixed point is the steady state (where
theta h no longer changes, the storage term vanishes whatever the step), so long steps carry
the film through its transient in a few steps at any speed: the film's own time scale is the
transit time of the contact, W / v, and the steps grow to 20 W / v. The stick phase, the
breakaway and the build-up of the film are resolved on the way (they are the first steps),
but only the steady end is the point's result. (A first step of 1e-3 W failed on the test rig
at 0.1 m/s: Newton stalled at the stick-slip transition of the first micrometres, the steps
cut to 1e-8 s; 0.05 W crosses the stick phase in a few steps and ran at every speed tried.)

- Inertia is off (``dynamics.inertia = false``): steady sliding has no acceleration, and the
  sudden start would only make the cord ring. Error control is off: it would hold the steps to
  the transient's accuracy, which the steady state does not need.
- The mount and the rest (``[load]``) are the case's. They do not depend on the speed, so
  :class:`SteadyRun` computes them once per process and starts every speed from the same
  rested state. The rest relaxes the rubber: the bundled NBR 70 series has
  sum g(tau > 30 s) ~ 1e-5, so the bulk hardly relaxes further while sliding (measured drift
  of the friction at 30 mm/s on the test rig: 1e-4 per 20 contact widths after the steady
  state).

**The criterion** (:class:`SteadyCriterion`): the point is steady at the first step whose
friction force and central film differ, each by less than ``tolerance`` (relative; the
friction relative to max(|F|, 1e-3 x the normal load)), from those of the last step at least
``window`` contact widths of sliding before it. Five widths are five renewals of the film in
the contact (its transit time W / v is the film's time scale), so a film still building
changes by far more than 1e-3 over them; a backward-Euler step dt damps a transient of time
scale tau by 1 / (1 + dt / tau), 1/21 for the longest steps. A run that slides
``max_distance`` contact widths without meeting it ends with ``steady = 0``. W is the contact
width at rest (:func:`contact_band`).
"""

from __future__ import annotations

import copy
from collections import OrderedDict
from dataclasses import asdict, dataclass

import numpy as np
import xarray as xr

from ..case import Case, Motion, case_to_toml
from ..errors import CaseError, SimulationError

#: The contact: where the total (fluid + solid) pressure exceeds this fraction of its maximum.
CONTACT_LEVEL = 0.1
#: The central film is the mean film over this central fraction of the contact.
CENTRAL_FRACTION = 0.2
#: The friction change is relative to max(|F|, FRICTION_FLOOR x the normal load).
FRICTION_FLOOR = 1e-3

#: Units and long names of the variables a point adds to the results Dataset.
POINT_VARIABLES = {
    "sliding_distance": ("m", "rod travel since the motion started"),
    "central_film_thickness": ("m", "mean film over the central 20 % of the contact"),
    "contact_width": ("m", "width of the band where fluid + solid pressure > 10 % of its max"),
}


@dataclass(frozen=True)
class SteadyCriterion:
    """When a constant-speed run is steady, and how it gets there (distances in contact widths
    W at rest; module docstring).

    tolerance
        Largest relative change of the friction force and of the central film over ``window``.
    window
        Sliding distance over which the change is judged [W].
    max_distance
        Sliding distance after which a run that is not steady stops (``steady = 0``) [W].
    first_step, max_step
        The first and the largest step [W of sliding].
    """

    tolerance: float = 1e-3
    window: float = 5.0
    max_distance: float = 1000.0
    first_step: float = 0.05
    max_step: float = 20.0

    def __post_init__(self) -> None:
        for name in ("tolerance", "window", "max_distance", "first_step", "max_step"):
            value = getattr(self, name)
            if not (isinstance(value, (int, float)) and np.isfinite(value) and value > 0):
                raise CaseError(f"steady-state criterion: {name} = {value!r}: must be a "
                                "positive finite number, e.g. tolerance = 1e-3, window = 5")
        if not self.tolerance < 1:
            raise CaseError(f"steady-state criterion: tolerance = {self.tolerance!r}: must be "
                            "below 1 (a relative change), e.g. 1e-3")
        if not self.first_step <= self.max_step:
            raise CaseError(f"steady-state criterion: first_step = {self.first_step!r} exceeds "
                            f"max_step = {self.max_step!r} (contact widths); e.g. 1e-3 and 20")
        if not self.window < self.max_distance:
            raise CaseError(f"steady-state criterion: window = {self.window!r} must be shorter "
                            f"than max_distance = {self.max_distance!r} (contact widths)")


def constant_speed_case(case: Case, speed: float) -> Case:
    """The case with the rod at ``speed`` [m/s] from t = 0 (a Stribeck point), quasi-static,
    without error control, the stationary comparison, frames, snapshots or plots. Its run
    length and steps are set from the contact width when it runs (:class:`SteadyRun`)."""
    if case.geometry.kind == "slider":
        raise CaseError("stribeck: geometry.kind = 'slider' is a rigid pad with no seal to "
                        "rest and no asperity contact; give a meshed seal (e.g. 'oring')")
    if not (np.isfinite(speed) and speed > 0):
        raise CaseError(f"stribeck: speed {speed!r} m/s: must be positive and finite")
    return case.model_copy(update={
        "motion": Motion(points=[(0.0, float(speed)), (1.0, float(speed))]),
        "dynamics": case.dynamics.model_copy(update={"inertia": False}),
        "solver": case.solver.model_copy(update={"error_tolerance": None}),
        "output": case.output.model_copy(update={"compare_stationary": False, "frames": 0,
                                                 "snapshots": [], "plots": False}),
        "title": f"{case.title} (steady at {speed:.4g} m/s)",
    })


def point_speed(case: Case) -> float:
    """The constant rod speed of a :func:`constant_speed_case` [m/s]."""
    pts = case.motion.points if case.motion.kind == "points" else None
    if not pts or len({v for _, v in pts}) != 1 or not pts[0][1] > 0:
        raise CaseError("a steady-state point needs a constant positive rod speed "
                        "(stribeck.constant_speed_case)")
    return float(pts[0][1])


def contact_band(x, p_total) -> tuple[float, float]:
    """The interval where ``p_total`` exceeds :data:`CONTACT_LEVEL` of its maximum, its ends
    interpolated linearly between nodes (the outermost crossings)."""
    x, p = np.asarray(x, float), np.asarray(p_total, float)
    level = CONTACT_LEVEL * float(np.max(p))
    inside = np.flatnonzero(p >= level)
    i, j = int(inside[0]), int(inside[-1])

    def cross(a, b):  # the crossing of the level between nodes a (outside) and b (inside)
        if p[a] >= level:
            return x[a]
        return x[a] + (level - p[a]) / (p[b] - p[a]) * (x[b] - x[a])

    left = x[i] if i == 0 else cross(i - 1, i)
    right = x[j] if j == len(x) - 1 else cross(j + 1, j)
    return float(left), float(right)


def central_film(profiles: dict) -> tuple[float, float]:
    """(central film, contact width) [m] of a state's film-node profiles: the mean of the
    piecewise-linear film over the central :data:`CENTRAL_FRACTION` of :func:`contact_band`."""
    x = np.asarray(profiles["x"], float)
    a, b = contact_band(x, np.asarray(profiles["fluid_pressure"])
                        + np.asarray(profiles["solid_pressure"]))
    mid, half = 0.5 * (a + b), 0.5 * CENTRAL_FRACTION * (b - a)
    xs = np.linspace(mid - half, mid + half, 41)
    return float(np.mean(np.interp(xs, x, np.asarray(profiles["film_thickness"])))), b - a


# the rested states of this process, by the case that made them (without its motion)
_RESTED: OrderedDict[str, tuple] = OrderedDict()
_RESTED_KEEP = 4


def _rest_key(case: Case) -> str:
    """The case as far as the mount and the rest see it: no motion, no step sizes."""
    solver = case.solver.model_copy(update={"dt_initial": 1.0, "dt_max": 1.0, "dt_min": 1.0,
                                            "max_steps": 1})
    return case_to_toml(case.model_copy(update={"motion": Motion(), "solver": solver,
                                                "title": ""}))


def rested_state(case: Case):
    """(state, contact width W [m]) of the case mounted and rested, the rod at rest: the
    model's ``initial_state``, which does not depend on the motion. Kept for the process (the
    last few cases), so the points of a curve rest once."""
    from ..build import build_model

    key = _rest_key(case)
    if key not in _RESTED:
        model = build_model(case.model_copy(update={"motion": Motion()}))
        state = model.initial_state()
        _RESTED[key] = (state, central_film(state.profiles)[1])
        while len(_RESTED) > _RESTED_KEEP:
            _RESTED.popitem(last=False)
    _RESTED.move_to_end(key)
    state, width = _RESTED[key]
    return copy.deepcopy(state), width


@dataclass(frozen=True)
class SteadyRun:
    """Run a :func:`constant_speed_case` to its steady state: ``SteadyRun(criterion)(case)``
    returns the results Dataset (module docstring). Picklable (a study's ``compute``).

    The Dataset is that of :func:`sealehl.simulate` over the steps taken (the rested state at
    t = 0 first), plus ``sliding_distance``, ``central_film_thickness`` and ``contact_width``
    over ``time``, the last state's profiles over ``node``, and the attributes ``steady``
    (1 or 0), ``speed``, ``contact_width_at_rest``, ``friction_change`` and ``film_change``
    (the last judged changes), the criterion's parameters (``steady_*``), ``status`` and, for
    a failed run, ``failure``; ``case`` is the case as run (its end time and steps from W).
    """

    criterion: SteadyCriterion = SteadyCriterion()

    def __getattr__(self, name: str):
        # a study engine keys and names its compute by module and qualified name: this one's
        # names the criterion too, so points run under another criterion are other points
        if name == "__qualname__":
            args = ",".join(f"{k}={v!r}" for k, v in asdict(self.criterion).items())
            return f"SteadyRun[{args}]"
        raise AttributeError(name)

    def __call__(self, case: Case) -> xr.Dataset:
        from ..build import build_model, step_control
        from ..results import Recorder
        from ..solver.stepping import StepInfo, StepperState, run_steps

        speed, c = point_speed(case), self.criterion
        try:
            state, width = rested_state(case)
        except SimulationError as exc:
            return _failed(case, speed, c, f"mount or rest: {exc}")
        scale = width / speed  # s per contact width of sliding
        first = c.first_step * scale
        run_case = case.model_copy(update={
            "motion": Motion(points=[(0.0, speed), (c.max_distance * scale, speed)]),
            "solver": case.solver.model_copy(update={
                "dt_initial": first, "dt_max": c.max_step * scale,
                "dt_min": min(case.solver.dt_min, 1e-3 * first)}),
        })
        model = build_model(run_case)
        recorder = Recorder(model)
        at = StepperState(0.0, first, 0, 0, 0, restart=True)
        extra = {k: [] for k in POINT_VARIABLES}
        load = abs(float(model.normal_force)) or 1.0
        marks: list[tuple[float, float, float]] = []  # (sliding, friction, central film)
        judged = (np.nan, np.nan)
        steady, failure, last = False, None, state

        def record(info):
            recorder(info)
            try:
                h_c, w = central_film(info.state.profiles)
            except (ValueError, IndexError):  # (a non-finite profile: check_finite says so)
                h_c = w = np.nan
            s = float(model.motion.displacement(info.time))
            for k, v in zip(POINT_VARIABLES, (s, h_c, w), strict=True):
                extra[k].append(v)
            recorder.check_finite()
            marks.append((s, float(info.state.outputs["friction_force"]), h_c))

        try:
            record(StepInfo(0, 0.0, 0.0, 0, state, False, at))
            for info in run_steps(model, c.max_distance * scale, step_control(run_case),
                                  model.motion.kinks, (), start=(state, at)):
                record(info)
                last = info.state
                change = _change(marks, c.window * width, load)
                if change is not None:
                    judged = change
                    if max(change) <= c.tolerance:
                        steady = True
                        break
        except SimulationError as exc:
            failure = str(exc)
        ds = recorder.dataset({"case": case_to_toml(run_case), "case_title": run_case.title,
                               "assumed_defaults": ""})
        for k, (units, long_name) in POINT_VARIABLES.items():
            ds[k] = ("time", np.asarray(extra[k]),
                     {"units": units, "long_name": long_name})
        _add_profiles(ds, last)
        ds.attrs.update(_attrs(speed, c, steady, width, judged))
        if failure:
            ds.attrs.update(status="failed", failure=failure)
        return ds


def _change(marks, distance: float, load: float) -> tuple[float, float] | None:
    """(friction change, film change) of the last mark against the last one at least
    ``distance`` of sliding before it, or None while there is none."""
    s, f, h = marks[-1]
    earlier = [m for m in marks[:-1] if m[0] <= s - distance]
    if not earlier:
        return None
    _, f0, h0 = earlier[-1]
    return (abs(f - f0) / max(abs(f), FRICTION_FLOOR * load),
            abs(h - h0) / max(abs(h), 1e-300))


def _add_profiles(ds: xr.Dataset, state) -> None:
    """The film-node profiles of ``state`` over ``node`` (the steady profiles)."""
    from ..output_variables import VARIABLES

    for name, values in getattr(state, "profiles", {}).items():
        units, long_name = (VARIABLES[name].units, VARIABLES[name].long_name) \
            if name in VARIABLES else ("1", name)
        ds[name] = ("node", np.asarray(values, float), {"units": units,
                                                        "long_name": long_name})


def _attrs(speed, c: SteadyCriterion, steady: bool, width: float, judged) -> dict:
    return {"speed": float(speed), "steady": int(steady), "contact_width_at_rest": float(width),
            "friction_change": float(judged[0]), "film_change": float(judged[1]),
            **{f"steady_{k}": float(v) for k, v in asdict(c).items()}}


def _failed(case: Case, speed: float, c: SteadyCriterion, message: str) -> xr.Dataset:
    """The Dataset of a point that failed before its motion (no steps)."""
    from ..results import CITATIONS

    ds = xr.Dataset(coords={"time": ("time", np.zeros(0), {"units": "s"})})
    ds.attrs.update({"case": case_to_toml(case), "case_title": case.title,
                     "citations": "\n".join(CITATIONS), "status": "failed",
                     "failure": message, **_attrs(speed, c, False, np.nan, (np.nan, np.nan))})
    return ds


def steady_point(case: Case) -> xr.Dataset:
    """:class:`SteadyRun` with the default :class:`SteadyCriterion`: the module-level compute of
    a Stribeck point (``Case -> Dataset``)."""
    return SteadyRun()(case)
