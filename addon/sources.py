# SPDX-License-Identifier: GPL-3.0-or-later
"""From a Blender object to a native job: an evaluated mesh (modifiers applied) with its world
matrix, or a volume's file for the current frame with a grid chosen among its grids."""
import os
import tempfile
from dataclasses import dataclass

import bpy
import numpy as np

from .bindings import Job, RidgesError, make_params

SCALAR_GRID_TYPES = {"FLOAT", "DOUBLE", "INT", "INT64", "BOOLEAN"}


@dataclass
class StartedJob:
    job: Job
    source_name: str
    temporary_file: str = ""
    from_object: bool = False  # source_name is a Blender object's (the result's parent)
    # The model was sent as (world - centre) / size (result.unnormalised undoes it).
    size: float = 1.0
    centre: tuple = (0.0, 0.0, 0.0)

    def source_object(self):
        return bpy.data.objects.get(self.source_name) if self.from_object else None

    def cleanup(self):
        if self.temporary_file and os.path.exists(self.temporary_file):
            os.remove(self.temporary_file)
        self.temporary_file = ""


def mesh_arrays(obj, depsgraph):
    """(vertices (V, 3) float32, triangles (T, 3) int32) of the evaluated object, in object
    coordinates."""
    evaluated = obj.evaluated_get(depsgraph)
    mesh = evaluated.to_mesh()
    try:
        mesh.calc_loop_triangles()
        vertices = np.empty(len(mesh.vertices) * 3, np.float32)
        mesh.vertices.foreach_get("co", vertices)
        triangles = np.empty(len(mesh.loop_triangles) * 3, np.int32)
        mesh.loop_triangles.foreach_get("vertices", triangles)
    finally:
        evaluated.to_mesh_clear()
    return vertices.reshape(-1, 3), triangles.reshape(-1, 3)


def matrix_rows(matrix):
    return np.array([list(row) for row in matrix], dtype=np.float64)


# Models whose size (world bounding-box diagonal) is outside this range are sent scaled to
# size 1: the library's voxel grids refuse voxels below about 1e-8 (an object of 0.2 mm failed),
# and far from 1 its absolute floors lose their meaning.
NORMAL_SIZES = (1e-2, 1e5)


def normalising(vertices, world):
    """(size, centre) to send the model as (world - centre) / size; (1, 0) when its size is
    ordinary."""
    if len(vertices) == 0:
        return 1.0, (0.0, 0.0, 0.0)
    w = vertices.astype(np.float64) @ world[:3, :3].T + world[:3, 3]
    lo, hi = w.min(0), w.max(0)
    size = float(np.linalg.norm(hi - lo))
    if not np.isfinite(size) or size == 0 or NORMAL_SIZES[0] <= size <= NORMAL_SIZES[1]:
        return 1.0, (0.0, 0.0, 0.0)
    return size, tuple((lo + hi) / 2)


def volume_file(volume):
    """(path of the current frame's VDB, temporary copy or ""): packed volumes are written to a
    temporary file first."""
    if volume.packed_file is not None:
        fd, path = tempfile.mkstemp(suffix=".vdb", prefix="ridges-")
        with os.fdopen(fd, "wb") as f:
            f.write(volume.packed_file.data)
        return path, path
    if not volume.filepath:
        raise RidgesError(f"volume '{volume.name}' has no file (procedural volumes cannot be "
                          "read from Python: bake or export it to a .vdb first)")
    volume.grids.load()
    path = volume.grids.frame_filepath or volume.filepath
    path = bpy.path.abspath(path, library=volume.library)
    if not os.path.isfile(path):
        raise RidgesError(f"volume '{volume.name}': file not found: {path}")
    return path, ""


def choose_grid(volume, wanted):
    """The grid name to extract: `wanted` if given (it must exist), else the first scalar grid."""
    volume.grids.load()
    if volume.grids.error_message:
        raise RidgesError(f"volume '{volume.name}': {volume.grids.error_message}")
    grids = [(g.name, g.data_type) for g in volume.grids]
    if not grids:
        raise RidgesError(f"volume '{volume.name}' has no grids")
    names = ", ".join(f"{n} ({t.lower()})" for n, t in grids)
    if wanted:
        if wanted not in [n for n, _ in grids]:
            raise RidgesError(f"volume '{volume.name}' has no grid '{wanted}'; it has {names}")
        return wanted
    for name, data_type in grids:
        if data_type in SCALAR_GRID_TYPES:
            return name
    raise RidgesError(f"volume '{volume.name}' has no scalar grid; it has {names}")


def start_external(settings, filepath="", polynomial="", box=None):
    """A job on a file any front end reads (mesh, VDB, NRRD, NIfTI, points, .rbs) or on a
    polynomial on a box, not on a Blender object: for batch renders and scripts."""
    params = make_params(**settings.params())
    if polynomial:
        if box is None or len(box) != 6:
            raise RidgesError("a polynomial needs a box: xmin xmax ymin ymax zmin zmax")
        return StartedJob(Job.start_polynomial(polynomial, box, params), "polynomial")
    path = bpy.path.abspath(filepath)
    if not os.path.isfile(path):
        raise RidgesError(f"file not found: {path}")
    name = os.path.basename(path)
    return StartedJob(Job.start_file(path, settings.grid, params), name)


def start(context, obj, settings):
    """Starts the job for `obj` with the scene's settings; raises RidgesError for objects it
    cannot take (nothing in the scene changes)."""
    if obj is None:
        raise RidgesError("no active object: select a mesh or a volume object")
    params = make_params(**settings.params())
    if obj.type == "MESH":
        vertices, triangles = mesh_arrays(obj, context.evaluated_depsgraph_get())
        if len(triangles) == 0:
            raise RidgesError(f"mesh '{obj.name}' has no faces")
        world = matrix_rows(obj.matrix_world)
        size, centre = normalising(vertices, world)
        if size != 1.0:
            world = np.diag([1 / size] * 3 + [1.0]) @ world
            world[:3, 3] -= np.asarray(centre) / size
            if params.scale > 0:
                params.scale /= size
        job = Job.start_mesh(vertices, triangles, world, params)
        return StartedJob(job, obj.name, from_object=True, size=size, centre=centre)
    if obj.type == "VOLUME":
        volume = obj.data
        path, temporary = volume_file(volume)
        try:
            grid = choose_grid(volume, settings.grid)
            # The library places the VDB's world by the object's matrix.
            job = Job.start_file(path, grid, params, matrix_rows(obj.matrix_world))
        except BaseException:
            if temporary:
                os.remove(temporary)
            raise
        return StartedJob(job, obj.name, temporary, from_object=True)
    raise RidgesError(f"'{obj.name}' is a {obj.type.lower()} object: select a mesh or a volume")
