# SPDX-License-Identifier: GPL-3.0-or-later
"""How far each ridge point must rise to be seen: ridges lie on the exact smooth surface, and
the mesh the user sees (the source's facets, the isosurface's triangles) passes a little above
or below it. Below a facet, a tube would be hidden; so every point gets the depth it lies under
the nearest shown triangle and that triangle's outward normal, and the Geometry Nodes group
lifts it by depth + tube radius."""
import numpy as np
from mathutils import Vector
from mathutils.bvhtree import BVHTree


def _outward(vertices, triangles):
    """+1 when the triangles wind outward (positive enclosed volume), -1 when inward. Open
    meshes get their majority's orientation, which is the best a winding can say."""
    v = vertices[triangles]
    volume = np.einsum("ij,ij->i", v[:, 0], np.cross(v[:, 1], v[:, 2])).sum()
    return 1.0 if volume >= 0 else -1.0


def surface_lift(points, covers, reach):
    """(lift (P,), direction (P, 3)) for world `points` under the world meshes `covers`
    [(vertices (V, 3), triangles (T, 3))]; points farther than `reach` from every cover are
    left where they are (direction 0)."""
    lift = np.zeros(len(points))
    direction = np.zeros((len(points), 3))
    for vertices, triangles in covers:
        if len(triangles) == 0 or len(points) == 0:
            continue
        vertices = np.asarray(vertices, dtype=np.float64)
        triangles = np.asarray(triangles, dtype=np.int64)
        sign = _outward(vertices, triangles)
        tree = BVHTree.FromPolygons(vertices.tolist(), triangles.tolist(), all_triangles=True)
        for i, p in enumerate(points.tolist()):
            location, normal, _, _ = tree.find_nearest(Vector(p), reach)
            if location is None:
                continue
            n = sign * np.array(normal)
            depth = max(0.0, float(np.dot(np.array(location) - p, n)))
            if depth >= lift[i] or not direction[i].any():
                lift[i], direction[i] = depth, n
    return lift, direction
