/* Ridges C ABI: plain C types only, for ctypes and other foreign callers.
 * No function throws or aborts; failures return a non-zero status and leave a message that
 * ridges_last_error() returns (per thread). */
#ifndef RIDGES_RIDGES_H
#define RIDGES_RIDGES_H

#include <stddef.h>

#if defined(_WIN32)
#define RIDGES_API __declspec(dllexport)
#else
#define RIDGES_API __attribute__((visibility("default")))
#endif

#ifdef __cplusplus
extern "C" {
#endif

/* Bumped whenever a function or struct of this header changes. */
#define RIDGES_ABI_VERSION 4

enum ridges_status { RIDGES_OK = 0, RIDGES_ERROR = 1 };
enum ridges_interior {
  RIDGES_INTERIOR_DEFAULT = 0,
  RIDGES_INTERIOR_BELOW = 1,
  RIDGES_INTERIOR_ABOVE = 2
};

RIDGES_API int ridges_abi_version(void);
RIDGES_API const char* ridges_version_string(void);
/* The message of the calling thread's last failure ("" if none). Valid until its next call. */
RIDGES_API const char* ridges_last_error(void);

/* Values ridges_probe_polynomial writes per point, in this order. */
#define RIDGES_PROBE_STRIDE 27
/* position[3] normal[3] k1 k2 t1[3] t2[3] phi1 phi2 P1 P2 b[4] c[5] */

/* Projects each of `count` points (xyz, 3 doubles each) onto polynomial(x,y,z) = iso on the box
 * (xmin xmax ymin ymax zmin zmax) and writes RIDGES_PROBE_STRIDE doubles per point to `out`.
 * Fails as a whole (and writes nothing) if any point does not project. */
RIDGES_API int ridges_probe_polynomial(const char* polynomial, const double box[6], double iso,
                                       int interior, const double* points, size_t count,
                                       double* out);

/* ---- Extraction jobs (ABI version 4) ----------------------------------------------------
 * A job runs one extraction on a native thread of its own. Start it, poll it (or wait), then
 * fetch the result into buffers the caller allocated from ridges_job_counts, and free it.
 * A job handle may be used from any thread. It is a token, never reused: after
 * ridges_job_free, the functions refuse it (RIDGES_ERROR with "not a live job handle" from
 * ridges_last_error, -1 from poll and wait, NULL from notice) and a second free is ignored
 * (it sets ridges_last_error); a free while another thread waits cancels the job and the wait
 * returns. Strings from ridges_job_error and ridges_job_notice are the calling thread's copy:
 * valid until that thread's next call to the same function. */

enum ridges_curvatures { RIDGES_MAX_RIDGES = 1, RIDGES_MIN_RIDGES = 2 };
enum ridges_job_state {
  RIDGES_JOB_RUNNING = 0,
  RIDGES_JOB_DONE = 1,
  RIDGES_JOB_FAILED = 2,
  RIDGES_JOB_CANCELLED = 3
};
/* Per-point classes, per-ridge curvature and end reasons, umbilic kinds: the JSON result's
 * strings (DESIGN.md section 6) in the order given here. */
enum ridges_point_class { RIDGES_CREST = 0, RIDGES_ELLIPTIC = 1, RIDGES_HYPERBOLIC = 2 };
enum ridges_end_reason {
  RIDGES_END_CLOSED = 0,
  RIDGES_END_UMBILIC = 1,
  RIDGES_END_BOUNDARY = 2,
  RIDGES_END_JUNCTION = 3,
  RIDGES_END_DEGENERATE = 4,
  RIDGES_END_LIMIT = 5
};
enum ridges_umbilic_kind {
  RIDGES_LEMON = 0,
  RIDGES_STAR = 1,
  RIDGES_MONSTAR = 2,
  RIDGES_DEGENERATE_UMBILIC = 3
};

/* Parameters of a job. Always fill with ridges_params_init first: it sets struct_size and the
 * defaults, so callers built against an older header keep working. Lengths are fractions of the
 * domain diagonal, as for the CLI's `extract`. */
typedef struct ridges_params {
  size_t struct_size;
  int curvatures; /* RIDGES_MAX_RIDGES | RIDGES_MIN_RIDGES */
  int has_iso;    /* 0: the source's default isovalue */
  double iso;
  int interior;          /* enum ridges_interior */
  int resolution;        /* meshes and point clouds: knots along the longest side (0: automatic) */
  int degree;            /* B-spline degree of grid sources (5) */
  double tolerance;      /* 1e-6 */
  double max_step;       /* 0: automatic */
  double max_turn;       /* radians, 0.03 */
  double seed_spacing;   /* 0: automatic */
  double min_length;     /* 0 */
  double min_strength;   /* 0 */
  double flat_curvature; /* < 0: the source's suggestion (0.5 for meshes, 0 otherwise) */
  int threads;           /* 0: all cores */
  int surface_mesh;      /* non-zero: also mesh the isosurface */
  int smoothing;         /* points, shells: Gaussian passes on the distance (-1: automatic) */
  double scale;          /* feature scale in model units (closed meshes; 0: from the mesh) */
  double min_confidence; /* drop ridges and umbilics below this confidence, 0..1 (0: keep all) */
  /* Seeds below this confidence start no ridge, 0..1; < 0: half of min_confidence. A caller that
   * keeps everything for a filter of its own (min_confidence 0) and shows what is above C traces
   * about as much as needed with C / 2. */
  double seed_confidence;
} ridges_params;

RIDGES_API void ridges_params_init(ridges_params* params);

typedef struct ridges_job ridges_job;

/* Each start function copies what it is given, validates it and returns at once with *job set,
 * or fails (status RIDGES_ERROR, *job = NULL, ridges_last_error() says why). params may be NULL
 * (defaults). */

/* An indexed triangle mesh: xyz (3 floats per vertex) in object coordinates, triangles (3 vertex
 * indices each), and the object's world matrix (16 doubles, row-major, translation in the last
 * column; NULL: identity). The result is in world coordinates. */
RIDGES_API int ridges_job_start_mesh(const float* xyz, size_t vertex_count, const int* triangles,
                                     size_t triangle_count, const double* world_matrix,
                                     const ridges_params* params, ridges_job** job);
/* Any file `ridges extract` reads (.vdb, .nrrd, .nii, meshes, points, .rbs); grid names the VDB
 * grid (NULL or "": the first scalar grid). world_matrix (16 doubles, row-major; NULL: identity)
 * places the file's own world (e.g. a Blender volume object's matrix_world): the result is moved
 * by it; a uniform scale also scales curvatures and lengths. */
RIDGES_API int ridges_job_start_file(const char* path, const char* grid, const double* world_matrix,
                                     const ridges_params* params, ridges_job** job);
/* polynomial(x, y, z) = iso on the box (xmin xmax ymin ymax zmin zmax). */
RIDGES_API int ridges_job_start_polynomial(const char* polynomial, const double box[6],
                                           const ridges_params* params, ridges_job** job);

/* The job's state (enum ridges_job_state), or -1 for a NULL job. progress (0..1) and the
 * current stage's name (NUL-terminated, truncated to stage_size) are written when non-NULL. */
RIDGES_API int ridges_job_poll(const ridges_job* job, double* progress, char* stage,
                               size_t stage_size);
/* Asks the job to stop; it ends soon after in RIDGES_JOB_CANCELLED (or DONE if it had finished). */
RIDGES_API void ridges_job_cancel(ridges_job* job);
/* Blocks until the job has ended and returns its final state. */
RIDGES_API int ridges_job_wait(ridges_job* job);
/* Why a job failed ("" while running or when done): this thread's copy (see above). */
RIDGES_API const char* ridges_job_error(const ridges_job* job);

typedef struct ridges_counts {
  size_t ridges, points, umbilics;
  size_t surface_vertices, surface_triangles; /* 0 unless params.surface_mesh */
  size_t notices;
} ridges_counts;

/* Sizes of a finished job's result (RIDGES_JOB_DONE), to allocate the buffers. */
RIDGES_API int ridges_job_counts(const ridges_job* job, ridges_counts* counts);

/* The B-spline field's domain box (xmin xmax ymin ymax zmin zmax) of a finished job, in the
 * field's coordinates, and its diagonal: lengths such as min_length are fractions of it. Either
 * may be NULL. */
RIDGES_API int ridges_job_domain(const ridges_job* job, double box[6], double* diagonal);

/* The allowed range of a numeric setting of ridges_params (its field name, e.g. "resolution"):
 * lo <= value <= hi, or lo < value < hi when *open is 1 (hi may be infinite). RIDGES_ERROR for an
 * unknown name. Any output may be NULL. */
RIDGES_API int ridges_setting_range(const char* name, double* lo, double* hi, int* open);

/* Buffers for ridges_job_fetch; each may be NULL (not written). Sizes in elements: P points,
 * R ridges, U umbilics, V surface vertices, T surface triangles. */
typedef struct ridges_buffers {
  double* points;             /* 3 P, world coordinates */
  long long* offsets;         /* R + 1: ridge r is points offsets[r] .. offsets[r+1]-1 */
  signed char* point_class;   /* P, enum ridges_point_class */
  double* k1;                 /* P */
  double* k2;                 /* P */
  double* residual;           /* P */
  signed char* curvature;     /* R: 0 max (k1 ridge), 1 min (k2 ridge) */
  signed char* closed;        /* R: 1 when closed (the first point is repeated at the end) */
  signed char* ends;          /* 2 R, enum ridges_end_reason */
  double* length;             /* R */
  double* strength;           /* R */
  double* sharpness;          /* R */
  double* umbilic_position;   /* 3 U */
  double* umbilic_index;      /* U: +0.5, -0.5 or 0 */
  signed char* umbilic_kind;  /* U, enum ridges_umbilic_kind */
  int* umbilic_ridges;        /* U: 1 or 3, 0 when degenerate */
  double* umbilic_k;          /* U: the common curvature */
  float* surface_vertices;    /* 3 V */
  int* surface_triangles;     /* 3 T */
  double* confidence;         /* P: 0..1, how far the ridge stands out of the sampling's noise */
  double* ridge_confidence;   /* R: length-weighted mean of its points' */
  double* umbilic_confidence; /* U */
} ridges_buffers;

RIDGES_API int ridges_job_fetch(const ridges_job* job, const ridges_buffers* buffers);
/* Notice i of a finished job (defaults the source took, repairs, extraction notes), or NULL. */
RIDGES_API const char* ridges_job_notice(const ridges_job* job, size_t i);
/* Writes the finished job's result as JSON (DESIGN.md section 6) to path. */
RIDGES_API int ridges_job_write_json(const ridges_job* job, const char* path);
/* Cancels if running, waits for the thread (or, when another thread is still in a call on
 * the job, lets that call finish and release it), releases everything. NULL, a freed or a
 * foreign handle are ignored. */
RIDGES_API void ridges_job_free(ridges_job* job);

#ifdef __cplusplus
}
#endif

#endif
