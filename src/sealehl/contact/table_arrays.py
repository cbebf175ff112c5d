"""Persson contact tables as plain arrays and back, so that a table can be kept between runs.

:func:`contact_table_arrays` turns one or more :class:`~.laws.ContactTable` of equal length
(the rows of a sliding-speed table, or the single table at rest) into a dict of stacked arrays;
:func:`contact_tables_from_arrays` rebuilds them exactly (the limited Hermite slopes are stored,
not recomputed). :func:`persson_contact_table` is :func:`sealehl.contact.persson.contact_table`
through a ``store``: any object with ``cached(tag, parts, build) -> dict of arrays`` (the store
of :mod:`sealehl.table_cache`, handed down by :mod:`sealehl.build`); this module reads no file.
"""

from __future__ import annotations

import hashlib
from collections.abc import Sequence

import numpy as np

from .laws import ContactTable
from .persson import DEFAULT_GAMMA, contact_table
from .psd import PSD
from .tables import HermiteTable

__all__ = ["PERSSON_TABLE_TAG", "contact_table_arrays", "contact_tables_from_arrays",
           "persson_contact_table"]

#: Name and code version of the stored Persson table at rest: bump when its math changes.
PERSSON_TABLE_TAG = "persson-contact/1"

_ROW_ARRAYS = ("separation", "pressure", "area")
_ROW_SCALARS = ("E_star", "gamma", "p_area", "u0")


def contact_table_arrays(tables: Sequence[ContactTable]) -> dict[str, np.ndarray]:
    """The numbers of ``tables`` (all of one length and one ``form``), stacked row by row."""
    forms = {t.form for t in tables}
    if len(forms) != 1:
        raise ValueError(f"contact_table_arrays: the tables mix forms {sorted(forms)}")
    out = {name: np.stack([getattr(t, name) for t in tables]) for name in _ROW_ARRAYS}
    out |= {name: np.array([getattr(t, name) for t in tables], float) for name in _ROW_SCALARS}
    out |= {f"log_pressure_{c}": np.stack([getattr(t.log_pressure, c) for t in tables])
            for c in "xyd"}
    out["form"] = np.array(forms.pop())
    return out


def contact_tables_from_arrays(arrays: dict) -> tuple[ContactTable, ...]:
    """The tables whose numbers :func:`contact_table_arrays` gave (equal bit for bit)."""
    form = str(arrays["form"])
    lx, ly, ld = (np.asarray(arrays[f"log_pressure_{c}"], float) for c in "xyd")
    return tuple(
        ContactTable(
            **{name: np.asarray(arrays[name][i], float) for name in _ROW_ARRAYS},
            **{name: float(arrays[name][i]) for name in _ROW_SCALARS},
            form=form, log_pressure=HermiteTable(lx[i], ly[i], ld[i]))
        for i in range(lx.shape[0]))


_MEMO: dict[str, ContactTable] = {}


def persson_contact_table(psd: PSD, E_star: float, gamma: float = DEFAULT_GAMMA,
                          form: str = "corrected", store=None) -> ContactTable:
    """Persson's table at rest of ``psd`` against rubber of modulus ``E_star`` [Pa] (the
    defaults of :func:`~.persson.contact_table`), its numbers kept in ``store`` when one is
    given; the same object again for the same inputs within a process."""
    parts = (psd.q, psd.C, float(E_star), float(gamma), form)
    memo = hashlib.sha1(repr(parts[2:]).encode() + psd.q.tobytes() + psd.C.tobytes()).hexdigest()
    hit = _MEMO.get(memo)
    if hit is not None:
        return hit

    def build():
        return contact_table_arrays([contact_table(psd, E_star, gamma, form)])

    arrays = build() if store is None else store.cached(PERSSON_TABLE_TAG, parts, build)
    table = contact_tables_from_arrays(arrays)[0]
    if len(_MEMO) > 64:
        _MEMO.clear()
    _MEMO[memo] = table
    return table
