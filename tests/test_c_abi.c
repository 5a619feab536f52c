/* The C ABI, compiled as C: a header that only C++ accepts would fail here. */
#include <math.h>
#include <pthread.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "ridges/ridges.h"

static int failures = 0;
#define CHECK(cond)                                                            \
  do {                                                                         \
    if (!(cond)) {                                                             \
      fprintf(stderr, "%s:%d: CHECK failed: %s\n", __FILE__, __LINE__, #cond); \
      ++failures;                                                              \
    }                                                                          \
  } while (0)

/* Ellipsoid x^2/9 + y^2/4 + z^2 = 1 (DESIGN.md section 4): umbilics at (+-ux, 0, +-uz). */
static const double A = 3, B = 2, C = 1;
static double umbilic_x(void) {
  return A * sqrt((A * A - B * B) / (A * A - C * C));
}
static double umbilic_z(void) {
  return C * sqrt((B * B - C * C) / (A * A - C * C));
}

typedef struct {
  ridges_counts n;
  double* points;
  long long* offsets;
  signed char* point_class;
  signed char* curvature;
  signed char* ends;
  double* length;
  double* umbilics;
  signed char* kind;
  float* surface_vertices;
  int* surface_triangles;
} result;

static int fetch(ridges_job* job, result* r) {
  memset(r, 0, sizeof *r);
  if (ridges_job_counts(job, &r->n) != RIDGES_OK) return 0;
  r->points = malloc(sizeof(double) * 3 * r->n.points + 1);
  r->offsets = malloc(sizeof(long long) * (r->n.ridges + 1));
  r->point_class = malloc(r->n.points + 1);
  r->curvature = malloc(r->n.ridges + 1);
  r->ends = malloc(2 * r->n.ridges + 1);
  r->length = malloc(sizeof(double) * r->n.ridges + 1);
  r->umbilics = malloc(sizeof(double) * 3 * r->n.umbilics + 1);
  r->kind = malloc(r->n.umbilics + 1);
  r->surface_vertices = malloc(sizeof(float) * 3 * r->n.surface_vertices + 1);
  r->surface_triangles = malloc(sizeof(int) * 3 * r->n.surface_triangles + 1);
  ridges_buffers b;
  memset(&b, 0, sizeof b);
  b.points = r->points;
  b.offsets = r->offsets;
  b.point_class = r->point_class;
  b.curvature = r->curvature;
  b.ends = r->ends;
  b.length = r->length;
  b.umbilic_position = r->umbilics;
  b.umbilic_kind = r->kind;
  b.surface_vertices = r->surface_vertices;
  b.surface_triangles = r->surface_triangles;
  return ridges_job_fetch(job, &b) == RIDGES_OK;
}

static void release(result* r) {
  free(r->points);
  free(r->offsets);
  free(r->point_class);
  free(r->curvature);
  free(r->ends);
  free(r->length);
  free(r->umbilics);
  free(r->kind);
  free(r->surface_vertices);
  free(r->surface_triangles);
}

/* Every umbilic sits at one of the four closed-form points moved by `place`, within tol. */
static void check_ellipsoid_umbilics(const result* r, const double rot[9], const double t[3],
                                     double tol) {
  CHECK(r->n.umbilics == 4);
  for (size_t u = 0; u < r->n.umbilics; ++u) {
    double best = INFINITY;
    for (int sx = -1; sx <= 1; sx += 2)
      for (int sz = -1; sz <= 1; sz += 2) {
        const double body[3] = {sx * umbilic_x(), 0, sz * umbilic_z()};
        double d2 = 0;
        for (int i = 0; i < 3; ++i) {
          const double w =
              rot[3 * i] * body[0] + rot[3 * i + 1] * body[1] + rot[3 * i + 2] * body[2] + t[i];
          d2 += (w - r->umbilics[3 * u + i]) * (w - r->umbilics[3 * u + i]);
        }
        if (sqrt(d2) < best) best = sqrt(d2);
      }
    CHECK(best < tol);
    if (best >= tol) fprintf(stderr, "umbilic %zu is %g from the closed form\n", u, best);
  }
}

static void test_polynomial_job(void) {
  const double box[6] = {-3.3, 3.3, -3.3, 3.3, -3.3, 3.3};
  ridges_params p;
  ridges_params_init(&p);
  CHECK(p.seed_confidence < 0); /* half of min_confidence, as the CLI */
  p.surface_mesh = 1;
  ridges_job* job = NULL;
  CHECK(ridges_job_start_polynomial("x^2/9+y^2/4+z^2-1", box, &p, &job) == RIDGES_OK);
  CHECK(job != NULL);
  double last = 0, progress = 0;
  char stage[32];
  int state;
  while ((state = ridges_job_poll(job, &progress, stage, sizeof stage)) == RIDGES_JOB_RUNNING) {
    CHECK(progress >= last && progress <= 1);
    last = progress;
  }
  CHECK(state == RIDGES_JOB_DONE);
  CHECK(ridges_job_wait(job) == RIDGES_JOB_DONE);
  CHECK(ridges_job_poll(job, &progress, stage, sizeof stage) == RIDGES_JOB_DONE);
  CHECK(progress == 1.0 && strcmp(stage, "done") == 0);
  CHECK(strcmp(ridges_job_error(job), "") == 0);
  result r;
  CHECK(fetch(job, &r));
  const double identity[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1}, zero[3] = {0, 0, 0};
  check_ellipsoid_umbilics(&r, identity, zero, 1e-6);
  /* Two closed ellipses and four arcs between umbilics, as the C++ tests find. */
  CHECK(r.n.ridges == 6);
  double domain[6];
  CHECK(ridges_job_domain(job, domain, NULL) == RIDGES_OK);
  CHECK(domain[0] == -3.3 && domain[5] == 3.3);
  CHECK(r.offsets[0] == 0 && r.offsets[r.n.ridges] == (long long)r.n.points);
  double total = 0;
  for (size_t i = 0; i < r.n.ridges; ++i) {
    CHECK(r.offsets[i + 1] - r.offsets[i] >= 2);
    CHECK(r.curvature[i] == 0 || r.curvature[i] == 1);
    CHECK(r.ends[2 * i] == RIDGES_END_CLOSED || r.ends[2 * i] == RIDGES_END_UMBILIC);
    total += r.length[i];
  }
  for (size_t i = 0; i < r.n.points; ++i)
    CHECK(r.point_class[i] >= RIDGES_CREST && r.point_class[i] <= RIDGES_HYPERBOLIC);
  for (size_t u = 0; u < r.n.umbilics; ++u) CHECK(r.kind[u] == RIDGES_LEMON);
  /* The three principal ellipses' perimeters (Ramanujan), summed. */
  const double ab[3][2] = {{A, B}, {B, C}, {A, C}};
  double perimeters = 0;
  for (int e = 0; e < 3; ++e) {
    const double a = ab[e][0], b = ab[e][1], h = (a - b) * (a - b) / ((a + b) * (a + b));
    perimeters += M_PI * (a + b) * (1 + 3 * h / (10 + sqrt(4 - 3 * h)));
  }
  CHECK(fabs(total / perimeters - 1) < 1e-4);
  /* The isosurface mesh lies on the ellipsoid. */
  CHECK(r.n.surface_vertices > 100 && r.n.surface_triangles > 100);
  double worst = 0;
  for (size_t v = 0; v < r.n.surface_vertices; ++v) {
    const float* x = r.surface_vertices + 3 * v;
    const double f = x[0] * x[0] / 9.0 + x[1] * x[1] / 4.0 + x[2] * x[2] - 1;
    if (fabs(f) > worst) worst = fabs(f);
  }
  CHECK(worst < 1e-5);
  for (size_t i = 0; i < 3 * r.n.surface_triangles; ++i)
    CHECK(r.surface_triangles[i] >= 0 && (size_t)r.surface_triangles[i] < r.n.surface_vertices);
  release(&r);
  CHECK(ridges_job_write_json(job, "/nonexistent-dir/x.json") == RIDGES_ERROR);
  CHECK(strstr(ridges_last_error(), "nonexistent-dir") != NULL);
  ridges_job_free(job);
}

/* A latitude-longitude unit sphere: closed and manifold (poles are single vertices). */
static void unit_sphere(int rings, int segments, float** xyz, size_t* nv, int** tris, size_t* nt) {
  *nv = (size_t)(2 + (rings - 1) * segments);
  *nt = (size_t)(2 * segments * (rings - 1));
  *xyz = malloc(sizeof(float) * 3 * *nv);
  *tris = malloc(sizeof(int) * 3 * *nt);
  float* v = *xyz;
  v[0] = 0, v[1] = 0, v[2] = 1;
  for (int i = 1; i < rings; ++i)
    for (int j = 0; j < segments; ++j) {
      const double th = M_PI * i / rings, ph = 2 * M_PI * j / segments;
      float* q = v + 3 * (1 + (i - 1) * segments + j);
      q[0] = (float)(sin(th) * cos(ph)), q[1] = (float)(sin(th) * sin(ph)), q[2] = (float)cos(th);
    }
  const int south = (int)*nv - 1;
  v[3 * south] = 0, v[3 * south + 1] = 0, v[3 * south + 2] = -1;
  int* t = *tris;
  for (int j = 0; j < segments; ++j) {
    const int j1 = (j + 1) % segments;
    *t++ = 0, *t++ = 1 + j, *t++ = 1 + j1;
    const int last = 1 + (rings - 2) * segments;
    *t++ = south, *t++ = last + j1, *t++ = last + j;
    for (int i = 1; i < rings - 1; ++i) {
      const int a = 1 + (i - 1) * segments, b = a + segments;
      *t++ = a + j, *t++ = b + j, *t++ = b + j1;
      *t++ = a + j, *t++ = b + j1, *t++ = a + j1;
    }
  }
}

static void test_mesh_job_with_world_matrix(void) {
  float* xyz;
  int* tris;
  size_t nv, nt;
  unit_sphere(96, 192, &xyz, &nv, &tris, &nt);
  /* world = translate(1, -2, 0.5) * rotate_z(90 degrees) * scale(A, B, C), row-major. */
  const double rot[9] = {0, -1, 0, 1, 0, 0, 0, 0, 1}, t[3] = {1, -2, 0.5};
  const double scale[3] = {A, B, C};
  double m[16] = {0};
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) m[4 * i + j] = rot[3 * i + j] * scale[j];
    m[4 * i + 3] = t[i];
  }
  m[15] = 1;
  ridges_params p;
  ridges_params_init(&p);
  p.resolution = 64;
  ridges_job* job = NULL;
  CHECK(ridges_job_start_mesh(xyz, nv, tris, nt, m, &p, &job) == RIDGES_OK);
  CHECK(ridges_job_wait(job) == RIDGES_JOB_DONE);
  if (ridges_job_poll(job, NULL, NULL, 0) != RIDGES_JOB_DONE)
    fprintf(stderr, "mesh job: %s\n", ridges_job_error(job));
  result r;
  CHECK(fetch(job, &r));
  check_ellipsoid_umbilics(&r, rot, t, 6.0 / 64); /* one voxel of the distance field */
  CHECK(r.n.ridges >= 6);
  release(&r);
  ridges_job_free(job);
  free(xyz);
  free(tris);
}

/* The tangle at a fine seed spacing: a job that runs for tens of seconds. */
static ridges_job* start_slow_job(void) {
  const double box[6] = {-3, 3, -3, 3, -3, 3};
  ridges_params p;
  ridges_params_init(&p);
  p.seed_spacing = 0.002;
  ridges_job* job = NULL;
  CHECK(ridges_job_start_polynomial("x^4-5*x^2+y^4-5*y^2+z^4-5*z^2+11.8", box, &p, &job) ==
        RIDGES_OK);
  return job;
}

static void test_cancel(void) {
  ridges_job* job = start_slow_job();
  ridges_job_cancel(job);
  CHECK(ridges_job_wait(job) == RIDGES_JOB_CANCELLED);
  CHECK(strcmp(ridges_job_error(job), "cancelled") == 0);
  ridges_counts n;
  CHECK(ridges_job_counts(job, &n) == RIDGES_ERROR);
  CHECK(strstr(ridges_last_error(), "cancelled") != NULL);
  ridges_job_free(job);
  /* Freeing a running job cancels it and returns. */
  ridges_job_free(start_slow_job());
}

/* A handle after ridges_job_free is refused, never dereferenced: every call answers with an
 * error and a second free is ignored (the handles are tokens that are never reused). */
static void test_freed_handle(void) {
  const double box[6] = {-3, 3, -3, 3, -3, 3};
  ridges_job* job = NULL;
  CHECK(ridges_job_start_polynomial("x^2/9+y^2/4+z^2-1", box, NULL, &job) == RIDGES_OK);
  CHECK(ridges_job_wait(job) == RIDGES_JOB_DONE);
  ridges_job_free(job);
  double progress = -1;
  CHECK(ridges_job_poll(job, &progress, NULL, 0) == -1);
  CHECK(ridges_job_wait(job) == -1);
  ridges_job_cancel(job);
  CHECK(strstr(ridges_job_error(job), "not a live job handle") != NULL);
  ridges_counts n;
  CHECK(ridges_job_counts(job, &n) == RIDGES_ERROR);
  CHECK(strstr(ridges_last_error(), "not a live job handle") != NULL);
  CHECK(ridges_job_notice(job, 0) == NULL);
  CHECK(ridges_job_write_json(job, "x.json") == RIDGES_ERROR);
  ridges_job_free(job); /* twice: ignored */
  CHECK(strstr(ridges_last_error(), "not a live job handle") != NULL);
  /* A pointer that never was a handle. */
  int not_a_job = 0;
  CHECK(ridges_job_wait((ridges_job*)&not_a_job) == -1);
  ridges_job_free((ridges_job*)&not_a_job);
  /* A new job never gets the freed handle back. */
  ridges_job* again = NULL;
  CHECK(ridges_job_start_polynomial("x^2/9+y^2/4+z^2-1", box, NULL, &again) == RIDGES_OK);
  CHECK(again != job);
  CHECK(ridges_job_wait(job) == -1);
  ridges_job_free(again);
}

static void* free_soon(void* job) {
  const struct timespec pause = {0, 200000000};
  nanosleep(&pause, NULL);
  ridges_job_free((ridges_job*)job);
  return NULL;
}

/* A free from another thread while this one waits: the job is cancelled, the wait returns, the
 * handle is dead afterwards. */
static void test_free_during_wait(void) {
  ridges_job* job = start_slow_job();
  pthread_t other;
  CHECK(pthread_create(&other, NULL, free_soon, job) == 0);
  CHECK(ridges_job_wait(job) == RIDGES_JOB_CANCELLED);
  CHECK(pthread_join(other, NULL) == 0);
  CHECK(ridges_job_wait(job) == -1);
}

static double now_seconds(void) {
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

/* Cancel reaches the loading stage too: a mesh at resolution 512 (its distance field takes many
 * seconds) cancelled 0.5 s into loading ends within 2 s. */
static void test_cancel_while_loading(void) {
  float* xyz;
  int* tris;
  size_t nv, nt;
  unit_sphere(96, 192, &xyz, &nv, &tris, &nt);
  ridges_params p;
  ridges_params_init(&p);
  p.resolution = 512;
  ridges_job* job = NULL;
  CHECK(ridges_job_start_mesh(xyz, nv, tris, nt, NULL, &p, &job) == RIDGES_OK);
  const struct timespec half = {0, 500000000};
  nanosleep(&half, NULL);
  char stage[64] = "";
  CHECK(ridges_job_poll(job, NULL, stage, sizeof stage) == RIDGES_JOB_RUNNING);
  const double t0 = now_seconds();
  ridges_job_cancel(job);
  CHECK(ridges_job_wait(job) == RIDGES_JOB_CANCELLED);
  const double seconds = now_seconds() - t0;
  if (seconds >= 2.0) fprintf(stderr, "cancel in '%s' took %.2f s\n", stage, seconds);
  CHECK(seconds < 2.0);
  CHECK(strcmp(stage, "loading") == 0 || strstr(stage, "distance") != NULL);
  ridges_job_free(job);
  free(xyz);
  free(tris);
}

static int failed_with(ridges_job* job, const char* text) {
  const int ok = ridges_job_wait(job) == RIDGES_JOB_FAILED && strstr(ridges_job_error(job), text);
  if (!ok) fprintf(stderr, "expected a failure with '%s', got '%s'\n", text, ridges_job_error(job));
  ridges_job_free(job);
  return ok;
}

static void test_bad_jobs(void) {
  ridges_job* job = (ridges_job*)&job; /* must be reset to NULL on failure */
  /* A vertex count whose 3x would wrap around is refused before anything is read. */
  {
    float one[3] = {0, 0, 0};
    int tri[3] = {0, 0, 0};
    CHECK(ridges_job_start_mesh(one, (size_t)-1 / 3 + 1, tri, 1, NULL, NULL, &job) == RIDGES_ERROR);
    CHECK(job == NULL);
    CHECK(strstr(ridges_last_error(), "2^31") != NULL);
    job = (ridges_job*)&job;
  }
  const double box[6] = {-3, 3, -3, 3, -3, 3};
  CHECK(ridges_job_start_polynomial("x^2+*y", box, NULL, &job) == RIDGES_OK);
  CHECK(failed_with(job, "column 5"));
  CHECK(ridges_job_start_polynomial(NULL, box, NULL, &job) == RIDGES_ERROR && job == NULL);
  ridges_params p;
  ridges_params_init(&p);
  p.struct_size = 8;
  CHECK(ridges_job_start_polynomial("x^2+y^2+z^2-4", box, &p, &job) == RIDGES_ERROR);
  CHECK(strstr(ridges_last_error(), "struct_size") != NULL);
  ridges_params_init(&p);
  p.curvatures = 0;
  CHECK(ridges_job_start_polynomial("x^2+y^2+z^2-4", box, &p, &job) == RIDGES_ERROR);
  ridges_params_init(&p);
  p.resolution = 1;
  CHECK(ridges_job_start_file("x.obj", NULL, NULL, &p, &job) == RIDGES_ERROR);
  ridges_params_init(&p);
  p.seed_confidence = 2;
  CHECK(ridges_job_start_polynomial("x^2+y^2+z^2-4", box, &p, &job) == RIDGES_ERROR);
  CHECK(strstr(ridges_last_error(), "seed_confidence") != NULL);
  CHECK(ridges_job_start_file("/nonexistent/volume.vdb", "", NULL, NULL, &job) == RIDGES_OK);
  CHECK(failed_with(job, "/nonexistent/volume.vdb"));
  CHECK(ridges_job_start_file("", NULL, NULL, NULL, &job) == RIDGES_ERROR);

  /* Meshes: empty, NaN, bad index. */
  const float tri[9] = {0, 0, 0, 1, 0, 0, 0, 1, 0};
  const int face[3] = {0, 1, 2}, bad_face[3] = {0, 1, 7};
  CHECK(ridges_job_start_mesh(NULL, 0, NULL, 0, NULL, NULL, &job) == RIDGES_OK);
  CHECK(failed_with(job, "empty"));
  CHECK(ridges_job_start_mesh(tri, 3, bad_face, 1, NULL, NULL, &job) == RIDGES_OK);
  CHECK(failed_with(job, "refers to vertex 7"));
  const float nan_tri[9] = {0, 0, 0, 1, 0, 0, 0, NAN, 0};
  CHECK(ridges_job_start_mesh(nan_tri, 3, face, 1, NULL, NULL, &job) == RIDGES_OK);
  CHECK(failed_with(job, "finite"));
  CHECK(ridges_job_start_mesh(tri, 3, NULL, 1, NULL, NULL, &job) == RIDGES_ERROR);

  /* NULL handles are refused, not dereferenced. */
  CHECK(ridges_job_poll(NULL, NULL, NULL, 0) == -1);
  CHECK(ridges_job_wait(NULL) == -1);
  ridges_job_cancel(NULL);
  ridges_job_free(NULL);
  ridges_counts n;
  CHECK(ridges_job_counts(NULL, &n) == RIDGES_ERROR);
  CHECK(ridges_job_notice(NULL, 0) == NULL);
}

int main(void) {
  CHECK(ridges_abi_version() == RIDGES_ABI_VERSION);
  CHECK(strlen(ridges_version_string()) > 0);

  const double box[6] = {-3, 3, -3, 3, -3, 3};
  const double points[6] = {0.1, 0.2, 2.5, -1.0, 1.0, 0.5};
  double out[2 * RIDGES_PROBE_STRIDE];
  CHECK(ridges_probe_polynomial("x^2+y^2+z^2-4", box, 0.0, RIDGES_INTERIOR_DEFAULT, points, 2,
                                out) == RIDGES_OK);
  for (int i = 0; i < 2; ++i) {
    const double* row = out + i * RIDGES_PROBE_STRIDE;
    CHECK(fabs(sqrt(row[0] * row[0] + row[1] * row[1] + row[2] * row[2]) - 2.0) < 1e-12);
    CHECK(fabs(row[6] - 0.5) < 1e-12 && fabs(row[7] - 0.5) < 1e-12);
  }
  CHECK(ridges_probe_polynomial("x^2+y^2+z^2-4", box, 0.0, RIDGES_INTERIOR_ABOVE, points, 1, out) ==
        RIDGES_OK);
  CHECK(fabs(out[6] + 0.5) < 1e-12);

  /* Bad input: an error status and a message, never a crash. */
  CHECK(ridges_probe_polynomial("x^2+*y", box, 0.0, 0, points, 1, out) == RIDGES_ERROR);
  CHECK(strstr(ridges_last_error(), "column 5") != NULL);
  const double flat[6] = {-3, 3, 1, 1, -3, 3};
  CHECK(ridges_probe_polynomial("x^2+y^2+z^2-4", flat, 0.0, 0, points, 1, out) == RIDGES_ERROR);
  CHECK(strstr(ridges_last_error(), "zero or negative size") != NULL);
  CHECK(ridges_probe_polynomial(NULL, box, 0.0, 0, points, 1, out) == RIDGES_ERROR);
  CHECK(ridges_probe_polynomial("x^2+y^2+z^2-4", box, 0.0, 7, points, 1, out) == RIDGES_ERROR);
  const double center[3] = {0, 0, 0};
  CHECK(ridges_probe_polynomial("x^2+y^2+z^2-4", box, 0.0, 0, center, 1, out) == RIDGES_ERROR);
  CHECK(strstr(ridges_last_error(), "point 1") != NULL);

  test_polynomial_job();
  test_freed_handle();
  test_free_during_wait();
  test_mesh_job_with_world_matrix();
  test_cancel();
  test_cancel_while_loading();
  test_bad_jobs();

  if (failures == 0) printf("c abi: all checks passed\n");
  return failures == 0 ? 0 : 1;
}
