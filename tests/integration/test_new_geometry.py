"""A new seal geometry touches two files (docs/architecture.md): its mesher module in
``sealehl/geometry/`` and its section class in ``sealehl/case/geometry.py``.

The test does exactly that to a copy of the installed package — a square-ring ``slab`` given by
its height and aspect ratio, meshed by a new module — and runs the copy in a
subprocess: the case file takes the new kind, the budget estimates it, the mesher meshes it and
the coupled model is built on it. No other file of the copy is edited (checked)."""

from __future__ import annotations

import filecmp
import json
import os
import shutil
import subprocess
import sys
import textwrap
from pathlib import Path

import sealehl

MESHER = '''\
"""A square ring's cross-section given by its height and aspect ratio (a test's new kind)."""

from __future__ import annotations

from .rectangle import rectangle_mesh


def slab_mesh(height, aspect, *, contact_element_size, element_size=None, y0=0.0, growth=0.08):
    """A block of the given height and length = aspect x height."""
    return rectangle_mesh(aspect * height, height, contact_element_size=contact_element_size,
                          element_size=element_size, y0=y0, growth=growth)
'''

SECTION = '''

from ..geometry.slab import slab_mesh  # noqa: E402


class SlabGeometry(_SealGeometry):
    """A block of a given height and length/height ratio (slab_mesh)."""

    kind: Literal["slab"] = "slab"
    mesh_function = staticmethod(slab_mesh)
    height: Length = Field(description="extent along y (away from the rod)")
    aspect: float = Field(gt=0.05, lt=20.0, description="length / height")

    def mesh_extent(self):
        length = self.aspect * self.height
        return length * self.height, length, self.element_size or self.contact_element_size, 0

    def size_label(self):
        return f"geometry.height = {self.height:.4g} m"

    def mesh_keywords(self):
        return {"height": self.height, "aspect": self.aspect, "y0": self.y_offset,
                **self._sizes()}
'''

RUN = textwrap.dedent('''
    import json, tomllib
    from importlib import resources
    import numpy as np
    import sealehl
    from sealehl.build import build_model, mesh_for_case
    from sealehl.build.budget import estimate_work
    from sealehl.case import case_from_dict
    data = tomllib.loads(resources.files("sealehl").joinpath("data/test_rig.toml").read_text())
    data["geometry"] = {"kind": "slab", "height": "2 mm", "aspect": 2.0, "width": "40 mm",
                        "contact_element_size": "0.2 mm"}
    data["motion"] = {"kind": "points", "points": [[0.0, 0.0], ["10 ms", "1 mm/s"]]}
    case = case_from_dict(data)
    mesh = mesh_for_case(case)
    X = np.asarray(mesh.nodes)
    film = X[mesh.node_sets["film"]]
    model = build_model(case)
    print(json.dumps({"package": sealehl.__file__, "kind": case.geometry.kind,
                      "length": float(np.ptp(X[:, 0])), "height": float(np.ptp(X[:, 1])),
                      "spacing": float(np.max(np.diff(np.sort(film[:, 0])))),
                      "cells_estimate": estimate_work(case).cells,
                      "cells": int(len(mesh.cells)), "model": type(model).__name__}))
''')


def test_a_new_geometry_kind_is_its_mesher_and_its_section(tmp_path):
    installed = Path(sealehl.__file__).parent
    copy = tmp_path / "sealehl"
    shutil.copytree(installed, copy, ignore=shutil.ignore_patterns("__pycache__"))
    (copy / "geometry" / "slab.py").write_text(MESHER)
    section = copy / "case" / "geometry.py"
    text = section.read_text()
    kinds = "(SliderGeometry, ORingGeometry, RectangleGeometry, LipGeometry, MeshFileGeometry)"
    assert kinds in text
    head, tail = text.split("\n#: The ``[geometry]`` kinds", 1)
    text = head + SECTION + "\n\n#: The ``[geometry]`` kinds" + tail.replace(
        kinds, kinds[:-1] + ", SlabGeometry)")
    section.write_text(text)
    # only the two files differ from the installed package
    changed = []
    for root, _dirs, files in os.walk(copy):
        for name in files:
            path = Path(root) / name
            original = installed / path.relative_to(copy)
            if not original.exists() or not filecmp.cmp(path, original, shallow=False):
                changed.append(str(path.relative_to(copy)))
    assert sorted(changed) == ["case/geometry.py", "geometry/slab.py"]

    env = {**os.environ, "PYTHONPATH": str(tmp_path)}
    proc = subprocess.run([sys.executable, "-c", RUN], capture_output=True, text=True, env=env,
                          cwd=tmp_path, timeout=600, check=False)
    assert proc.returncode == 0, proc.stderr[-3000:]
    out = json.loads(proc.stdout.strip().splitlines()[-1])
    assert Path(out["package"]).parent == copy  # the copy ran, not the installed package
    assert out["kind"] == "slab" and out["model"] == "SealModel"
    # 2 mm high at aspect 2: a 4 mm x 2 mm block (gmsh places the corners exactly)
    assert abs(out["length"] - 4e-3) < 1e-12 and abs(out["height"] - 2e-3) < 1e-12
    # the film nodes are spaced by the contact element size (uniform block: to rounding)
    assert abs(out["spacing"] - 2e-4) < 1e-9
    # the budget's cell estimate comes from the section's mesh_extent (within a factor 2)
    assert 0.5 <= out["cells_estimate"] / out["cells"] <= 2.0
