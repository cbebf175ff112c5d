"""VTU output of the deformed seal for ParaView: one ``.vtu`` per time plus a ``.pvd`` collection.

Files, in ``directory``: ``{name}_00000.vtu``, ``{name}_00001.vtu``, ... (binary, zlib, written
with meshio) and ``{name}.pvd`` listing them with their times. Open the ``.pvd`` in ParaView for
the animation. Every file is written to a temporary name and renamed (atomic), and the ``.pvd``
is rewritten after each step, so a run that stops early still leaves a valid series.

Points are the *deformed* positions ``X + u`` (z = 0) unless ``deformed=False``; the displacement
is also stored, so "Warp By Vector" with scale -1 recovers the reference shape. Vectors are
written with three components (z = 0) as ParaView expects.

Point data: ``displacement`` [m], ``velocity`` [m/s] and any extra arrays; ``film_data`` arrays
(one value per film node, in film order) are scattered onto the mesh nodes (0 elsewhere), e.g.
``fluid_pressure`` [Pa]. Cell data: any arrays, typically :func:`stress_cell_data` of the
cell-averaged Cauchy stress.
"""

from __future__ import annotations

import os
import tempfile
from collections.abc import Mapping, Sequence
from pathlib import Path
from xml.sax.saxutils import quoteattr

import numpy as np

from ..geometry.mesh import Mesh

_FILE_MODE = 0o644  # mkstemp creates 0600; results are ordinary readable files


def stress_cell_data(stress: np.ndarray) -> dict[str, np.ndarray]:
    """Components, von Mises and hydrostatic pressure of a Cauchy stress per cell [Pa].

    ``stress`` has shape (E, 4) as ``[s_xx, s_yy, s_zz, s_xy]`` (``zz`` is out of plane: plane
    strain, or the hoop stress when axisymmetric) or (E, 3, 3). Returns ``stress_xx``,
    ``stress_yy``, ``stress_zz``, ``stress_xy``,

    .. math::  \\sigma_{vM} = \\sqrt{\\tfrac12[(s_{xx}-s_{yy})^2 + (s_{yy}-s_{zz})^2
               + (s_{zz}-s_{xx})^2] + 3 s_{xy}^2}

    as ``von_mises`` and ``hydrostatic_pressure`` :math:`p = -(s_{xx}+s_{yy}+s_{zz})/3`.
    """
    s = np.asarray(stress, dtype=float)
    if s.ndim == 3 and s.shape[1:] == (3, 3):
        s = np.stack([s[:, 0, 0], s[:, 1, 1], s[:, 2, 2], s[:, 0, 1]], axis=1)
    if s.ndim != 2 or s.shape[1] != 4:
        raise ValueError(f"stress must have shape (E, 4) or (E, 3, 3), got {np.shape(stress)}")
    xx, yy, zz, xy = s.T
    vm = np.sqrt(0.5 * ((xx - yy) ** 2 + (yy - zz) ** 2 + (zz - xx) ** 2) + 3.0 * xy**2)
    return {
        "stress_xx": xx,
        "stress_yy": yy,
        "stress_zz": zz,
        "stress_xy": xy,
        "von_mises": vm,
        "hydrostatic_pressure": -(xx + yy + zz) / 3.0,
    }


def _as_point_array(name: str, value: np.ndarray, n: int) -> np.ndarray:
    a = np.asarray(value, dtype=float)
    if a.shape[:1] != (n,):
        raise ValueError(f"point data {name!r} must have {n} rows (one per node), got {a.shape}")
    if a.ndim == 2 and a.shape[1] == 2:  # 2D vector -> 3 components for ParaView
        a = np.column_stack([a, np.zeros(n)])
    return a


def _atomic_write_text(path: Path, text: str) -> None:
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.", suffix=".tmp")
    try:
        with os.fdopen(fd, "w", encoding="utf-8") as f:
            f.write(text)
        os.chmod(tmp, _FILE_MODE)
        os.replace(tmp, path)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise


class VTUSeries:
    """Append snapshots of the deformed mesh to a VTU series with a ``.pvd`` collection.

    Example::

        series = VTUSeries("out/vtu", mesh)
        for t, u, v, sigma in steps:
            series.write(t, u, velocity=v, cell_data=stress_cell_data(sigma))
    """

    def __init__(
        self, directory: str | Path, mesh: Mesh, *, name: str = "seal", deformed: bool = True
    ) -> None:
        if not name or any(c in name for c in '/\\:*?"<>|'):
            raise ValueError(f"name {name!r} must be a plain file stem")
        self.directory = Path(directory)
        self.mesh = mesh
        self.name = name
        self.deformed = deformed
        self.entries: list[tuple[float, str]] = []

    @property
    def pvd_path(self) -> Path:
        """The ``.pvd`` collection file."""
        return self.directory / f"{self.name}.pvd"

    def write(
        self,
        time: float,
        displacement: np.ndarray,
        *,
        velocity: np.ndarray | None = None,
        point_data: Mapping[str, np.ndarray] | None = None,
        film_data: Mapping[str, np.ndarray] | None = None,
        cell_data: Mapping[str, np.ndarray] | None = None,
    ) -> Path:
        """Write one snapshot at ``time`` [s] and update the ``.pvd``; returns the ``.vtu`` path.

        ``displacement`` and ``velocity`` have shape (N, 2); ``point_data`` arrays (N,) or
        (N, k); ``film_data`` arrays (n_film,) in film order; ``cell_data`` arrays (E,) or (E, k).
        """
        import meshio

        mesh = self.mesh
        n, e = mesh.n_nodes, mesh.n_cells
        u = _as_point_array("displacement", displacement, n)
        if u.shape != (n, 3):
            raise ValueError(f"displacement must have shape ({n}, 2), got {np.shape(displacement)}")
        xy = mesh.nodes + (u[:, :2] if self.deformed else 0.0)
        points = np.column_stack([xy, np.zeros(n)])
        pdata = {"displacement": u}
        if velocity is not None:
            pdata["velocity"] = _as_point_array("velocity", velocity, n)
        for key, value in (point_data or {}).items():
            pdata[key] = _as_point_array(key, value, n)
        film = mesh.node_sets.get("film", np.zeros(0, dtype=np.int64))
        for key, value in (film_data or {}).items():
            v = np.asarray(value, dtype=float)
            if v.shape[:1] != (len(film),):
                raise ValueError(
                    f"film data {key!r} must have {len(film)} rows (one per film node), "
                    f"got {v.shape}"
                )
            full = np.zeros((n, *v.shape[1:]))
            full[film] = v
            pdata[key] = full
        cdata = {}
        for key, value in (cell_data or {}).items():
            c = np.asarray(value, dtype=float)
            if c.shape[:1] != (e,):
                raise ValueError(f"cell data {key!r} must have {e} rows (one per cell), got {c.shape}")
            cdata[key] = [c]

        self.directory.mkdir(parents=True, exist_ok=True)
        filename = f"{self.name}_{len(self.entries):05d}.vtu"
        path = self.directory / filename
        out = meshio.Mesh(points, [("quad", mesh.cells)], point_data=pdata, cell_data=cdata)
        fd, tmp = tempfile.mkstemp(dir=self.directory, prefix=f".{filename}.", suffix=".tmp")
        os.close(fd)
        try:
            meshio.write(tmp, out, file_format="vtu")
            os.chmod(tmp, _FILE_MODE)
            os.replace(tmp, path)
        except BaseException:
            Path(tmp).unlink(missing_ok=True)
            raise
        self.entries.append((float(time), filename))
        self._write_pvd()
        return path

    def _write_pvd(self) -> None:
        rows = "\n".join(
            f'    <DataSet timestep="{t!r}" group="" part="0" file={quoteattr(f)}/>'
            for t, f in self.entries
        )
        text = (
            '<?xml version="1.0"?>\n'
            '<VTKFile type="Collection" version="0.1" byte_order="LittleEndian">\n'
            f"  <Collection>\n{rows}\n  </Collection>\n</VTKFile>\n"
        )
        _atomic_write_text(self.pvd_path, text)


def write_vtu_series(
    directory: str | Path,
    mesh: Mesh,
    times: Sequence[float],
    displacements: Sequence[np.ndarray],
    *,
    velocities: Sequence[np.ndarray] | None = None,
    cell_data: Sequence[Mapping[str, np.ndarray]] | None = None,
    film_data: Sequence[Mapping[str, np.ndarray]] | None = None,
    name: str = "seal",
    deformed: bool = True,
) -> Path:
    """Write a whole series at once (one entry per time); returns the ``.pvd`` path."""
    times = list(times)
    if len(displacements) != len(times):
        raise ValueError(f"{len(times)} times but {len(displacements)} displacement fields")
    for label, seq in (("velocities", velocities), ("cell_data", cell_data), ("film_data", film_data)):
        if seq is not None and len(seq) != len(times):
            raise ValueError(f"{len(times)} times but {len(seq)} entries in {label}")
    series = VTUSeries(directory, mesh, name=name, deformed=deformed)
    for k, t in enumerate(times):
        series.write(
            t,
            displacements[k],
            velocity=None if velocities is None else velocities[k],
            cell_data=None if cell_data is None else cell_data[k],
            film_data=None if film_data is None else film_data[k],
        )
    return series.pvd_path
