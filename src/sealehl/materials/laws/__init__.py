"""The shipped hyperelastic laws, one per module; importing this package registers them all.

Every module here defines one law (its energy with the equation, closed-form derivatives, fit
basis, small-strain shear modulus) and registers it in :mod:`sealehl.materials.registry`. The
modules are found by listing this folder, so a new law is one new file here (docs/materials.md).
"""

from __future__ import annotations

from importlib import import_module
from pkgutil import iter_modules

#: Names of the law modules, imported (and so registered) in alphabetical order.
MODULES = tuple(sorted(m.name for m in iter_modules(__path__) if not m.name.startswith("_")))

for _name in MODULES:
    import_module(f"{__name__}.{_name}")
