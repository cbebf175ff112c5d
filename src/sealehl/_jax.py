"""JAX set-up shared by every physics module: 64-bit floats, CPU, a persistent compile cache.

Import ``jax`` and ``jnp`` from here (``from sealehl._jax import jax, jnp``) so that double
precision is switched on before any array is made.

Compiled XLA programs that took over 0.5 s to compile (the solid assembly and the film
interface Jacobian of a seal model: several seconds each) are kept on disk, so the next run of
the same mesh starts without compiling. The folder is ``$SEALEHL_JAX_CACHE``, else
``$XDG_CACHE_HOME/sealehl/jax`` (``~/.cache/sealehl/jax``); ``SEALEHL_JAX_CACHE=""`` switches
the cache off. (The derived tables of a case are kept beside it, in ``tables/``:
:mod:`sealehl.table_cache`, ``$SEALEHL_TABLE_CACHE``.)
"""

from __future__ import annotations

import os
from pathlib import Path

import jax

jax.config.update("jax_enable_x64", True)


def _cache_dir() -> str | None:
    explicit = os.environ.get("SEALEHL_JAX_CACHE")
    if explicit is not None:
        return explicit or None
    base = os.environ.get("XDG_CACHE_HOME") or str(Path.home() / ".cache")
    return str(Path(base) / "sealehl" / "jax")


if (_dir := _cache_dir()) is not None:
    jax.config.update("jax_compilation_cache_dir", _dir)
    jax.config.update("jax_persistent_cache_min_compile_time_secs", 0.5)

import jax.numpy as jnp

__all__ = ["jax", "jnp"]
