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
