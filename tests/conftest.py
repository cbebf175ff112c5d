"""Shared test setup.

Layout: ``unit/<package>/`` tests one package of ``src/sealehl`` in isolation, ``integration/``
runs whole cases through :func:`sealehl.simulate`/:func:`sealehl.run`, ``verification/`` compares
against independent references (DESIGN.md §3), ``cli/`` drives the ``sealehl`` command.
"""

from __future__ import annotations

from pathlib import Path

import pytest

#: The repository root (examples/, docs/ and benchmarks/ live there).
REPO = Path(__file__).resolve().parents[1]


@pytest.fixture
def repo() -> Path:
    """The repository root."""
    return REPO


@pytest.fixture(scope="session", autouse=True)
def _table_cache(tmp_path_factory):
    """One folder of derived tables (:mod:`sealehl.table_cache`) for the whole session, under
    pytest's temporary folder: the processes a test starts (the stationary child, the CLI)
    read the tables the session built, and no test reads or writes the user's cache."""
    patch = pytest.MonkeyPatch()
    patch.setenv("SEALEHL_TABLE_CACHE", str(tmp_path_factory.mktemp("tables")))
    yield
    patch.undo()
