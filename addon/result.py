# SPDX-License-Identifier: GPL-3.0-or-later
"""An extraction result as numpy arrays, and the filtering and splitting by ridge type that the
scene's curves are drawn from (no Blender needed, so it is tested on its own)."""
from dataclasses import dataclass, field

import numpy as np

# Ridge types: curvature (max = ridge of k1, min = ridge of k2) and per-point class, in the order
# of the C ABI's enums (type id = 3 * curvature + class).
CURVATURES = ("max", "min")
CLASSES = ("crest", "elliptic", "hyperbolic")
RIDGE_TYPES = tuple(f"{c}-{k}" for c in CURVATURES for k in CLASSES)
UMBILIC_KINDS = ("lemon", "star", "monstar", "degenerate")
END_REASONS = ("closed", "umbilic", "boundary", "junction", "degenerate", "limit")


@dataclass
class RidgeResult:
    """What ridges_job_fetch returns (see ridges.h for the meaning of each array)."""
    points: np.ndarray            # (P, 3) world coordinates
    offsets: np.ndarray           # (R + 1,)
    point_class: np.ndarray       # (P,) 0 crest, 1 elliptic, 2 hyperbolic
    k1: np.ndarray
    k2: np.ndarray
    residual: np.ndarray
    curvature: np.ndarray         # (R,) 0 max, 1 min
    closed: np.ndarray
    ends: np.ndarray              # (R, 2)
    length: np.ndarray
    strength: np.ndarray
    sharpness: np.ndarray
    umbilic_position: np.ndarray  # (U, 3)
    umbilic_index: np.ndarray
    umbilic_kind: np.ndarray
    umbilic_ridges: np.ndarray
    umbilic_k: np.ndarray
    surface_vertices: np.ndarray  # (V, 3), empty unless asked for
    surface_triangles: np.ndarray
    confidence: np.ndarray = None          # (P,) 0..1
    ridge_confidence: np.ndarray = None    # (R,)
    umbilic_confidence: np.ndarray = None  # (U,)
    diagonal: float = 1.0         # of the field's domain: relative lengths refer to it
    notices: list = field(default_factory=list)

    @property
    def ridge_count(self):
        return len(self.offsets) - 1


@dataclass
class Filters:
    """Which ridges are drawn: lengths relative to the domain diagonal, like the CLI's
    --min-length; strength and sharpness as defined in DESIGN.md section 6."""
    min_length: float = 0.0
    min_strength: float = 0.0
    min_sharpness: float = 0.0
    types: tuple = RIDGE_TYPES
    min_confidence: float = 0.0


def _confident(values, count, minimum):
    if values is None or minimum <= 0:
        return np.ones(count, dtype=bool)
    return values >= minimum


def kept_ridges(result, filters):
    """Boolean mask over ridges that pass the filters."""
    return ((result.length >= filters.min_length * result.diagonal)
            & (result.strength >= filters.min_strength)
            & (result.sharpness >= filters.min_sharpness)
            & _confident(result.ridge_confidence, result.ridge_count, filters.min_confidence))


def _ridge_and_type_of_points(result):
    """(ridge index, type id into RIDGE_TYPES) of every point."""
    ridge = np.repeat(np.arange(result.ridge_count), np.diff(result.offsets))
    return ridge, result.curvature[ridge].astype(np.int64) * 3 + result.point_class


def shown_ridges(result, filters):
    """Boolean mask over ridges drawn: kept by the filters and with a point of a shown type."""
    keep = kept_ridges(result, filters)
    if result.ridge_count == 0 or len(filters.types) == len(RIDGE_TYPES):
        return keep
    ridge, type_id = _ridge_and_type_of_points(result)
    shown_type = np.isin(type_id, [RIDGE_TYPES.index(t) for t in filters.types])
    return keep & (np.bincount(ridge, weights=shown_type, minlength=result.ridge_count) > 0)


def kept_umbilics(result, filters):
    """Boolean mask over umbilics that pass the confidence filter."""
    return _confident(result.umbilic_confidence, len(result.umbilic_position),
                      filters.min_confidence)


def typed_polylines(result, filters=Filters()):
    """{ridge type: [index arrays into result.points]} for the kept ridges. A ridge whose points
    change class is cut into runs; consecutive runs share their boundary point, so the drawn
    network stays connected."""
    out = {t: [] for t in RIDGE_TYPES if t in filters.types}
    if result.ridge_count == 0 or not out:
        return out
    counts = np.diff(result.offsets)
    ridge_of_point, type_id = _ridge_and_type_of_points(result)
    keep = kept_ridges(result, filters)
    n = len(type_id)
    # A run starts at a ridge's first point or where the type changes.
    start = np.zeros(n, dtype=bool)
    start[result.offsets[:-1][counts > 0]] = True
    start[1:] |= type_id[1:] != type_id[:-1]
    starts = np.flatnonzero(start)
    stops = np.append(starts[1:], n)  # exclusive
    ridge_end = result.offsets[1:][ridge_of_point[starts]]
    # Share the next run's first point when it belongs to the same ridge.
    stops = np.where(stops < ridge_end, stops + 1, stops)
    for s, e in zip(starts.tolist(), stops.tolist()):
        if e - s < 2 or not keep[ridge_of_point[s]]:
            continue
        name = RIDGE_TYPES[type_id[s]]
        if name in out:
            out[name].append(np.arange(s, e))
    return out


@dataclass
class TypedMesh:
    """One ridge type as a mesh of edges: `index` into result.points per vertex (a point shared
    by two runs appears in both), `edges` (E, 2) into those vertices, and the per-point
    attributes the Geometry Nodes filters and shaders read."""
    index: np.ndarray
    edges: np.ndarray
    attributes: dict


def point_attributes(result, index):
    """{name: (values, kind)} for the result points `index`: kind is "FLOAT" or "INT". Ridge
    values (curvature, length, strength, ...) are repeated on each point of the ridge; length
    is a fraction of the model size (result.diagonal), like the Min Length filter."""
    ridge = _ridge_and_type_of_points(result)[0][index]
    out = {
        "k1": (result.k1[index], "FLOAT"),
        "k2": (result.k2[index], "FLOAT"),
        "curvature": (result.curvature[ridge], "INT"),  # 0 max (k1), 1 min (k2)
        "class": (result.point_class[index], "INT"),    # 0 crest, 1 elliptic, 2 hyperbolic
        "ridge_id": (ridge, "INT"),
        "length": (result.length[ridge] / result.diagonal, "FLOAT"),
        "strength": (result.strength[ridge], "FLOAT"),
        "sharpness": (result.sharpness[ridge], "FLOAT"),
    }
    ones = np.ones(len(index))
    out["confidence"] = (ones if result.confidence is None else result.confidence[index], "FLOAT")
    out["ridge_confidence"] = (ones if result.ridge_confidence is None
                               else result.ridge_confidence[ridge], "FLOAT")
    return out


def typed_meshes(result):
    """{ridge type: TypedMesh} of every ridge (nothing filtered: the filters run in Blender)."""
    out = {}
    for kind, runs in typed_polylines(result).items():
        if runs:
            index = np.concatenate(runs)
            sizes = np.array([len(r) for r in runs])
            starts = np.concatenate([[0], np.cumsum(sizes)[:-1]])
            # Edges join consecutive vertices of a run, not the last of one to the next's first.
            first = np.concatenate([np.arange(s, s + n - 1) for s, n in zip(starts, sizes)])
            edges = np.stack([first, first + 1], axis=1)
        else:
            index, edges = np.zeros(0, np.int64), np.zeros((0, 2), np.int64)
        out[kind] = TypedMesh(index, edges, point_attributes(result, index))
    return out


def unnormalised(result, size, centre):
    """The result of a model that was sent as (world - centre) / size, back in world units:
    lengths times size, curvatures over it; strength (the integral of |k| along a ridge),
    sharpness and confidence have no unit."""
    from dataclasses import replace
    centre = np.asarray(centre, np.float64)
    return replace(
        result, points=result.points * size + centre, k1=result.k1 / size, k2=result.k2 / size,
        length=result.length * size, umbilic_position=result.umbilic_position * size + centre,
        umbilic_k=result.umbilic_k / size, diagonal=result.diagonal * size,
        surface_vertices=(result.surface_vertices * size + centre).astype(np.float32))
