# SPDX-License-Identifier: GPL-3.0-or-later
"""ctypes bindings of the job API in native/include/ridges/ridges.h (no Blender needed).

A Job runs on the library's own native thread; Python only starts, polls and fetches, so Blender's
UI stays responsive and no Python thread is involved.
"""
import ctypes

import numpy as np

from . import native_library
from .result import RidgeResult

RUNNING, DONE, FAILED, CANCELLED = 0, 1, 2, 3
MAX_RIDGES, MIN_RIDGES = 1, 2
INTERIOR = {"DEFAULT": 0, "BELOW": 1, "ABOVE": 2}


class RidgesError(RuntimeError):
    """The native library refused the input or the job failed; the text says why."""


class Params(ctypes.Structure):
    _fields_ = [
        ("struct_size", ctypes.c_size_t),
        ("curvatures", ctypes.c_int),
        ("has_iso", ctypes.c_int),
        ("iso", ctypes.c_double),
        ("interior", ctypes.c_int),
        ("resolution", ctypes.c_int),
        ("degree", ctypes.c_int),
        ("tolerance", ctypes.c_double),
        ("max_step", ctypes.c_double),
        ("max_turn", ctypes.c_double),
        ("seed_spacing", ctypes.c_double),
        ("min_length", ctypes.c_double),
        ("min_strength", ctypes.c_double),
        ("flat_curvature", ctypes.c_double),
        ("threads", ctypes.c_int),
        ("surface_mesh", ctypes.c_int),
        ("smoothing", ctypes.c_int),
        ("scale", ctypes.c_double),
        ("min_confidence", ctypes.c_double),
        ("seed_confidence", ctypes.c_double),
    ]


class Counts(ctypes.Structure):
    _fields_ = [(name, ctypes.c_size_t) for name in
                ("ridges", "points", "umbilics", "surface_vertices", "surface_triangles",
                 "notices")]


_P = ctypes.c_void_p
_BUFFER_FIELDS = [
    "points", "offsets", "point_class", "k1", "k2", "residual", "curvature", "closed", "ends",
    "length", "strength", "sharpness", "umbilic_position", "umbilic_index", "umbilic_kind",
    "umbilic_ridges", "umbilic_k", "surface_vertices", "surface_triangles", "confidence",
    "ridge_confidence", "umbilic_confidence",
]


class Buffers(ctypes.Structure):
    _fields_ = [(name, _P) for name in _BUFFER_FIELDS]


_library = None


def library():
    """The loaded library with its prototypes declared (raises native_library.LibraryError)."""
    global _library
    if _library is not None:
        return _library
    lib = native_library.load()
    job_p = ctypes.c_void_p
    job_pp = ctypes.POINTER(ctypes.c_void_p)
    params_p = ctypes.POINTER(Params)
    protos = {
        "ridges_last_error": (ctypes.c_char_p, []),
        "ridges_version_string": (ctypes.c_char_p, []),
        "ridges_params_init": (None, [params_p]),
        "ridges_job_start_mesh": (ctypes.c_int, [_P, ctypes.c_size_t, _P, ctypes.c_size_t, _P,
                                                 params_p, job_pp]),
        "ridges_job_start_file": (ctypes.c_int, [ctypes.c_char_p, ctypes.c_char_p, _P,
                                                 params_p, job_pp]),
        "ridges_job_start_polynomial": (ctypes.c_int, [ctypes.c_char_p,
                                                       ctypes.POINTER(ctypes.c_double), params_p,
                                                       job_pp]),
        "ridges_job_poll": (ctypes.c_int, [job_p, ctypes.POINTER(ctypes.c_double),
                                           ctypes.c_char_p, ctypes.c_size_t]),
        "ridges_job_cancel": (None, [job_p]),
        "ridges_job_wait": (ctypes.c_int, [job_p]),
        "ridges_job_error": (ctypes.c_char_p, [job_p]),
        "ridges_job_counts": (ctypes.c_int, [job_p, ctypes.POINTER(Counts)]),
        "ridges_job_domain": (ctypes.c_int, [job_p, ctypes.POINTER(ctypes.c_double),
                                             ctypes.POINTER(ctypes.c_double)]),
        "ridges_setting_range": (ctypes.c_int, [ctypes.c_char_p, ctypes.POINTER(ctypes.c_double),
                                                ctypes.POINTER(ctypes.c_double),
                                                ctypes.POINTER(ctypes.c_int)]),
        "ridges_job_fetch": (ctypes.c_int, [job_p, ctypes.POINTER(Buffers)]),
        "ridges_job_notice": (ctypes.c_char_p, [job_p, ctypes.c_size_t]),
        "ridges_job_write_json": (ctypes.c_int, [job_p, ctypes.c_char_p]),
        "ridges_job_free": (None, [job_p]),
    }
    for name, (restype, argtypes) in protos.items():
        fn = getattr(lib, name)
        fn.restype = restype
        fn.argtypes = argtypes
    _library = lib
    return lib


def _text(b):
    return b.decode("utf-8", "replace") if b else ""


def _check(status):
    if status != 0:
        raise RidgesError(_text(library().ridges_last_error()))


def _matrix(rows):
    if rows is None:
        return None
    return np.ascontiguousarray(rows, dtype=np.float64).reshape(16)


def setting_range(name):
    """(lo, hi, open) of a numeric setting, from the library's one table (run/settings.hpp)."""
    lo, hi, is_open = ctypes.c_double(), ctypes.c_double(), ctypes.c_int()
    _check(library().ridges_setting_range(name.encode(), ctypes.byref(lo), ctypes.byref(hi),
                                          ctypes.byref(is_open)))
    return lo.value, hi.value, bool(is_open.value)


def make_params(**values):
    """Params with the library's defaults, then the given fields (names as in ridges_params)."""
    p = Params()
    library().ridges_params_init(ctypes.byref(p))
    for key, value in values.items():
        if value is None:
            continue
        if key == "iso":
            p.has_iso, p.iso = 1, float(value)
        elif key == "interior":
            p.interior = INTERIOR[value] if isinstance(value, str) else int(value)
        elif key == "curvatures":
            p.curvatures = {"MAX": MAX_RIDGES, "MIN": MIN_RIDGES, "BOTH": 3}[value] \
                if isinstance(value, str) else int(value)
        elif hasattr(p, key) and key != "struct_size":
            setattr(p, key, type(getattr(p, key))(value))
        else:
            raise ValueError(f"unknown parameter {key!r}")
    return p


class Job:
    """One extraction on a native thread. Use start_mesh / start_file / start_polynomial."""

    def __init__(self, handle):
        self._handle = handle

    # -- starting ---------------------------------------------------------------------------
    @classmethod
    def _start(cls, fn, *args):
        lib = library()
        handle = ctypes.c_void_p()
        _check(getattr(lib, fn)(*args, ctypes.byref(handle)))
        return cls(handle)

    @classmethod
    def start_mesh(cls, vertices, triangles, world_matrix=None, params=None):
        """vertices: (V, 3) in object coordinates; triangles: (T, 3) vertex indices;
        world_matrix: 4x4 (rows), the object's matrix_world; the result is in world space."""
        v = np.ascontiguousarray(vertices, dtype=np.float32).reshape(-1, 3)
        t = np.ascontiguousarray(triangles, dtype=np.int32).reshape(-1, 3)
        m = _matrix(world_matrix)
        return cls._start("ridges_job_start_mesh", v.ctypes.data if v.size else None, len(v),
                          t.ctypes.data if t.size else None, len(t),
                          m.ctypes.data if m is not None else None,
                          ctypes.byref(params or make_params()))

    @classmethod
    def start_file(cls, path, grid="", params=None, world_matrix=None):
        """world_matrix: 4x4 (rows) placing the file's world (a volume object's matrix_world);
        the library moves the result by it."""
        m = _matrix(world_matrix)
        return cls._start("ridges_job_start_file", str(path).encode(), (grid or "").encode(),
                          m.ctypes.data if m is not None else None,
                          ctypes.byref(params or make_params()))

    @classmethod
    def start_polynomial(cls, expression, box, params=None):
        b = (ctypes.c_double * 6)(*[float(x) for x in box])
        return cls._start("ridges_job_start_polynomial", expression.encode(), b,
                          ctypes.byref(params or make_params()))

    # -- running ----------------------------------------------------------------------------
    def poll(self):
        """(state, progress 0..1, stage name)."""
        progress = ctypes.c_double()
        stage = ctypes.create_string_buffer(64)
        state = library().ridges_job_poll(self._live(), ctypes.byref(progress), stage, 64)
        return state, progress.value, _text(stage.value)

    def cancel(self):
        library().ridges_job_cancel(self._live())

    def wait(self):
        """Blocks (without holding Python's lock) until the job ends; returns its state."""
        return library().ridges_job_wait(self._live())

    def error(self):
        return _text(library().ridges_job_error(self._live()))

    def write_json(self, path):
        _check(library().ridges_job_write_json(self._live(), str(path).encode()))

    # -- results ----------------------------------------------------------------------------
    def fetch(self):
        """The finished job's RidgeResult; raises RidgesError if it failed or was cancelled."""
        lib = library()
        handle = self._live()
        counts = Counts()
        _check(lib.ridges_job_counts(handle, ctypes.byref(counts)))
        diagonal = ctypes.c_double()
        _check(lib.ridges_job_domain(handle, None, ctypes.byref(diagonal)))
        n_p, n_r, n_u = counts.points, counts.ridges, counts.umbilics
        arrays = {
            "points": np.empty((n_p, 3), np.float64),
            "offsets": np.empty(n_r + 1, np.int64),
            "point_class": np.empty(n_p, np.int8),
            "k1": np.empty(n_p, np.float64),
            "k2": np.empty(n_p, np.float64),
            "residual": np.empty(n_p, np.float64),
            "curvature": np.empty(n_r, np.int8),
            "closed": np.empty(n_r, np.int8),
            "ends": np.empty((n_r, 2), np.int8),
            "length": np.empty(n_r, np.float64),
            "strength": np.empty(n_r, np.float64),
            "sharpness": np.empty(n_r, np.float64),
            "umbilic_position": np.empty((n_u, 3), np.float64),
            "umbilic_index": np.empty(n_u, np.float64),
            "umbilic_kind": np.empty(n_u, np.int8),
            "umbilic_ridges": np.empty(n_u, np.int32),
            "umbilic_k": np.empty(n_u, np.float64),
            "surface_vertices": np.empty((counts.surface_vertices, 3), np.float32),
            "surface_triangles": np.empty((counts.surface_triangles, 3), np.int32),
            "confidence": np.empty(n_p, np.float64),
            "ridge_confidence": np.empty(n_r, np.float64),
            "umbilic_confidence": np.empty(n_u, np.float64),
        }
        buffers = Buffers(**{name: arrays[name].ctypes.data for name in _BUFFER_FIELDS})
        _check(lib.ridges_job_fetch(handle, ctypes.byref(buffers)))
        notices = [_text(lib.ridges_job_notice(handle, i)) for i in range(counts.notices)]
        return RidgeResult(diagonal=diagonal.value, notices=notices, **arrays)

    def free(self):
        if self._handle is not None:
            library().ridges_job_free(self._handle)
            self._handle = None

    def _live(self):
        if self._handle is None:
            raise RidgesError("the job was already freed")
        return self._handle

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.free()

    def __del__(self):
        try:
            self.free()
        except Exception:  # interpreter shutdown: the library may be gone
            pass


def run(job):
    """Waits for `job`, returns its result and frees it; raises RidgesError on failure."""
    with job:
        state = job.wait()
        if state != DONE:
            raise RidgesError(job.error() or "the job did not finish")
        return job.fetch()


def version():
    return _text(library().ridges_version_string())

