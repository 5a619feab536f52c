# SPDX-License-Identifier: GPL-3.0-or-later
"""How far each ridge point must rise to be seen: ridges lie on the exact smooth surface, and
the mesh the user sees (the source's facets, the isosurface's triangles) passes a little above
or below it. Below a facet, a tube would be hidden; so every point gets the depth it lies under
the nearest shown triangle and that triangle's outward normal, and the Geometry Nodes group
lifts it by depth + tube radius."""
import numpy as np
from mathutils.bvhtree import BVHTree


def _outward(vertices, triangles):
    """+1 when the triangles wind outward (positive enclosed volume), -1 when inward. Open
    meshes get their majority's orientation, which is the best a winding can say."""
    v = vertices[triangles]
    volume = np.einsum("ij,ij->i", v[:, 0], np.cross(v[:, 1], v[:, 2])).sum()
    return 1.0 if volume >= 0 else -1.0


def _median_edge(vertices, triangles):
    v = vertices[triangles]
    return float(np.median(np.linalg.norm(v[:, 1] - v[:, 0], axis=1)))


def surface_lift(points, covers, reach, offsets=None):
    """(lift (P,), direction (P, 3)) for world `points` under the world meshes `covers`
    [(vertices (V, 3), triangles (T, 3))]; points farther than `reach` from every cover are
    left where they are (direction 0). With the ridges' `offsets`, points closer together than
    a quarter of a cover's edge are queried only every so often and interpolated between (the
    depth under a triangle changes over its width, not between neighbouring ridge points)."""
    lift = np.zeros(len(points))
    direction = np.zeros((len(points), 3))
    if len(points) == 0:
        return lift, direction
    spacing = np.linalg.norm(np.diff(points, axis=0), axis=1)
    if offsets is not None:
        spacing = np.delete(spacing, np.asarray(offsets[1:-1]) - 1)  # not across ridges
    step_length = float(np.median(spacing)) if len(spacing) else 0.0
    for vertices, triangles in covers:
        if len(triangles) == 0:
            continue
        vertices = np.asarray(vertices, dtype=np.float64)
        triangles = np.asarray(triangles, dtype=np.int64)
        sign = _outward(vertices, triangles)
        every = 1
        if offsets is not None and step_length > 0:
            every = max(1, int(0.25 * _median_edge(vertices, triangles) / step_length))
        queried = _queried(len(points), offsets, every)
        tree = BVHTree.FromPolygons(vertices.tolist(), triangles.tolist(), all_triangles=True)
        # Only the queries in Python; the arithmetic on all points at once.
        found = [tree.find_nearest(p, reach) for p in points[queried].tolist()]
        hit = np.array([f[0] is not None for f in found], dtype=bool)
        depth = np.zeros(len(queried))
        normal = np.zeros((len(queried), 3))
        if hit.any():
            location = np.array([f[0] for f in found if f[0] is not None])
            normal[hit] = sign * np.array([f[1] for f in found if f[0] is not None])
            depth[hit] = np.maximum(
                0.0, np.einsum("ij,ij->i", location - points[queried][hit], normal[hit]))
        # Between queried points (each ridge's ends are queried), linear in the point index.
        at = np.arange(len(points))
        depth = np.interp(at, queried, depth)
        normal = np.stack([np.interp(at, queried, normal[:, a]) for a in range(3)], axis=1)
        length = np.linalg.norm(normal, axis=1)
        normal = np.divide(normal, length[:, None], out=np.zeros_like(normal),
                           where=length[:, None] > 0.5)
        # A cover that has no triangle near a point says nothing about it (it must not clear
        # another cover's direction).
        found_here = length > 0.5
        better = found_here & ((depth > lift) | ~direction.any(axis=1))
        lift[better], direction[better] = depth[better], normal[better]
    return lift, direction


def _queried(count, offsets, every):
    """Point indices to query: every `every`-th, plus each ridge's first and last point."""
    picked = np.zeros(count, dtype=bool)
    picked[::every] = True
    picked[-1] = True
    if offsets is not None:
        ends = np.asarray(offsets)
        picked[ends[:-1][ends[:-1] < count]] = True
        picked[ends[1:] - 1] = True
    return np.flatnonzero(picked)
