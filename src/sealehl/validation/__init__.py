"""Verification cases: each computes a quantity and compares it with an independent reference.

Register a case with :func:`verification_case`; ``sealehl validate`` (and :func:`run_all`) runs
every registered case. Case modules live beside this file and are listed in :data:`MODULES`.

A case function takes no arguments and returns a :class:`Check` (or a list of them): the value
sealehl computed, the reference value, the tolerance and how they are compared.
"""

from __future__ import annotations

import importlib
import inspect
import time
from collections.abc import Callable
from dataclasses import asdict, dataclass, field

#: Modules (relative to this package) that define verification cases.
MODULES: list[str] = ["film", "contact", "materials", "solid", "gland", "ehl"]


@dataclass(frozen=True)
class Check:
    """One verification result.

    ``value`` and ``reference`` are compared as ``|value - reference| <= tolerance`` (absolute)
    unless ``relative`` is set, in which case as ``|value - reference| <= tolerance * |reference|``.
    ``passed`` may be given directly for checks that are not a single number (e.g. an inequality
    that must hold at every node); then ``value``/``reference`` describe the worst case.
    """

    name: str
    value: float
    reference: float
    tolerance: float
    relative: bool = False
    description: str = ""
    passed: bool | None = None
    seconds: float = field(default=0.0, compare=False)

    def __post_init__(self) -> None:
        if self.passed is None:
            bound = self.tolerance * (abs(self.reference) if self.relative else 1.0)
            object.__setattr__(self, "passed", bool(abs(self.value - self.reference) <= bound))

    def as_dict(self) -> dict:
        d = asdict(self)
        return {k: d[k] for k in ("name", "passed", "value", "reference", "tolerance", "relative",
                                  "description", "seconds")}


_REGISTRY: dict[str, Callable[[], Check | list[Check]]] = {}


def verification_case(name: str) -> Callable:
    """Decorator registering a verification case function under ``name``."""

    def register(func: Callable[[], Check | list[Check]]) -> Callable[[], Check | list[Check]]:
        if name in _REGISTRY:
            raise ValueError(f"verification case {name!r} registered twice")
        _REGISTRY[name] = func
        return func

    return register


def registered() -> dict[str, Callable[[], Check | list[Check]]]:
    """All registered case functions, importing the case modules first."""
    for module in MODULES:
        importlib.import_module(f"{__name__}.{module}")
    return dict(_REGISTRY)


def run_all(names: list[str] | None = None, plot_dir=None) -> list[Check]:
    """Run the registered cases (all, or those named) and return their checks.

    Cases whose function takes a ``plot_dir`` argument draw their comparison figure there
    when it is given.
    """
    cases = registered()
    if names:
        from ..errors import CaseError, close_match_hint

        for n in names:
            if n not in cases:
                raise CaseError(
                    f"validate: no case {n!r}.{close_match_hint(n, cases)} "
                    f"Cases: {', '.join(sorted(cases))}"
                )
        cases = {n: cases[n] for n in names}
    out: list[Check] = []
    for func in cases.values():
        t0 = time.perf_counter()
        wants_plot = "plot_dir" in inspect.signature(func).parameters
        result = func(plot_dir=plot_dir) if wants_plot else func()
        dt = time.perf_counter() - t0
        checks = result if isinstance(result, list) else [result]
        for c in checks:
            object.__setattr__(c, "seconds", dt / len(checks))
        out.extend(checks)
    return out
