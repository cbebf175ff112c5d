"""Readers of the fitting commands' data files: stress-stretch tests and DMA master curves.

CSV tables read by :func:`sealehl.io.tables.read_rows`, every value checked against the ranges
the fits accept (:data:`.hyperelastic_fit.STRETCH_RANGE`, :data:`.prony_fit.FREQUENCY_RANGE`,
...); errors name the file, line and column. Used by ``sealehl material fit`` and ``fit-prony``.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from ..errors import CaseError, close_match_hint
from ..io.tables import read_rows, require_rows
from .drivers import MODES
from .hyperelastic_fit import MAX_STRESS, STRETCH_RANGE
from .prony_fit import FREQUENCY_RANGE, MODULUS_RANGE


def _check_range(table, values, column: str, lo: float, hi: float, unit: str = "") -> None:
    bad = np.flatnonzero((values < lo) | (values > hi))
    if bad.size:
        raise CaseError(
            f"{table.where(table.lines[bad[0]])}, column {column!r}: {float(values[bad[0]])!r}; "
            f"allowed {lo:g} .. {hi:g}{unit}"
        )


def read_stress_stretch_csv(path: str | Path, field: str = "data file"
                            ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Read ``stretch,stress_Pa,mode`` (nominal stress; mode uniaxial|biaxial|planar).

    Read by :func:`sealehl.io.tables.read_rows` (UTF-8, a header naming the columns); stretches
    in :data:`.hyperelastic_fit.STRETCH_RANGE`, |stress| <= ``MAX_STRESS`` Pa.
    """
    table = read_rows(path, field, columns=("stretch", "stress_Pa", "mode"), header="required")
    require_rows(table, 1)
    data = table.numbers(("stretch", "stress_Pa"), positive=("stretch",))
    lam, P = data[:, 0], data[:, 1]
    _check_range(table, lam, "stretch", *STRETCH_RANGE, " (a stretch, not a strain)")
    _check_range(table, P, "stress_Pa", -MAX_STRESS, MAX_STRESS, " Pa")
    modes = []
    for lineno, m in zip(table.lines, table.text("mode"), strict=True):
        if m.lower() not in MODES:
            raise CaseError(
                f"{table.where(lineno)}, column 'mode': {m!r} is not a test mode."
                f"{close_match_hint(m.lower(), MODES)} Allowed: {', '.join(MODES)}"
            )
        modes.append(m.lower())
    return lam, P, np.array(modes)


def read_dma_csv(path: str | Path, field: str = "data file"
                 ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Read ``frequency_Hz,storage_Pa,loss_Pa`` (a master curve, all values positive).

    Read by :func:`sealehl.io.tables.read_rows`; frequencies in
    :data:`.prony_fit.FREQUENCY_RANGE`, moduli in :data:`.prony_fit.MODULUS_RANGE`.
    """
    names = ("frequency_Hz", "storage_Pa", "loss_Pa")
    table = read_rows(path, field, columns=names, header="required")
    require_rows(table, 1)
    data = table.numbers(names, positive=names)
    _check_range(table, data[:, 0], "frequency_Hz", *FREQUENCY_RANGE, " Hz")
    for k in (1, 2):
        _check_range(table, data[:, k], names[k], *MODULUS_RANGE, " Pa")
    return data[:, 0], data[:, 1], data[:, 2]
