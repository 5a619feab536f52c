// The C ABI: every entry point catches everything, so no exception crosses into the caller.
#include <algorithm>
#include <cstdint>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <unordered_map>
#include <vector>

#include "job.hpp"
#include "ridges/error.hpp"
#include "ridges/extract/extraction_result.hpp"
#include "ridges/output/result_files.hpp"
#include "ridges/output/result_json.hpp"
#include "ridges/readers/load_source.hpp"
#include "ridges/ridges.h"
#include "ridges/run/probe.hpp"
#include "ridges/run/settings.hpp"

namespace {

thread_local std::string last_error;

template <typename Body>
int guarded(Body&& body) {
  try {
    body();
    last_error.clear();
    return RIDGES_OK;
  } catch (const std::bad_alloc&) {
    last_error = ridges::kOutOfMemoryMessage;
  } catch (const std::exception& e) {
    last_error = e.what();
  } catch (...) {
    last_error = "unknown error";
  }
  return RIDGES_ERROR;
}

std::optional<ridges::Interior> to_interior(int interior) {
  switch (interior) {
    case RIDGES_INTERIOR_DEFAULT:
      return std::nullopt;
    case RIDGES_INTERIOR_BELOW:
      return ridges::Interior::Below;
    case RIDGES_INTERIOR_ABOVE:
      return ridges::Interior::Above;
    default:
      throw ridges::Error("interior must be 0 (default), 1 (below) or 2 (above)");
  }
}

ridges::SourceSpec spec_from(const ridges_params& p) {
  ridges::SourceSpec spec;
  if (p.has_iso) spec.iso = p.iso;
  spec.interior = to_interior(p.interior);
  spec.resolution = p.resolution;
  spec.degree = p.degree;
  spec.smoothing = p.smoothing;
  spec.scale = p.scale;
  return spec;
}

// struct_size guards against callers whose struct layout is not this header's.
ridges_params checked_params(const ridges_params* given) {
  ridges_params p;
  ridges_params_init(&p);
  if (!given) return p;
  if (given->struct_size != sizeof(ridges_params))
    throw ridges::Error("ridges_params.struct_size is wrong: call ridges_params_init first");
  p = *given;
  if (p.curvatures < 1 || p.curvatures > 3)
    throw ridges::Error("curvatures must be RIDGES_MAX_RIDGES, RIDGES_MIN_RIDGES or both");
  return p;  // numeric ranges: validated with every other front end's (run/settings.hpp)
}

ridges::RunRequest request_from(const ridges_params& p, ridges::SourceSpec spec) {
  ridges::RunRequest r;
  r.spec = std::move(spec);
  ridges::ExtractionOptions& e = r.options;
  e.max_ridges = (p.curvatures & RIDGES_MAX_RIDGES) != 0;
  e.min_ridges = (p.curvatures & RIDGES_MIN_RIDGES) != 0;
  e.tolerance = p.tolerance;
  e.max_step = p.max_step;
  e.max_turn = p.max_turn;
  e.seed_spacing = p.seed_spacing;
  e.min_length = p.min_length;
  e.min_strength = p.min_strength;
  e.threads = p.threads;
  e.min_confidence = p.min_confidence;
  e.seed_confidence = p.seed_confidence;
  if (p.flat_curvature >= 0) r.flat_curvature = p.flat_curvature;
  r.surface_mesh = p.surface_mesh != 0;
  return r;
}

// A job handle is a token, not a pointer: the table maps live tokens to their jobs, and tokens
// are never reused, so a handle used after ridges_job_free (or freed twice) is refused with an
// error instead of touching freed memory. A call in progress holds its job (shared_ptr), so a
// free from another thread cannot destroy it under that call.
using JobPtr = std::shared_ptr<ridges::capi::Job>;

class JobTable {
 public:
  ridges_job* add(JobPtr job) {
    std::lock_guard lock(mutex_);
    next_ += kStride;
    live_.emplace(next_, std::move(job));
    return reinterpret_cast<ridges_job*>(next_);
  }
  // nullptr for NULL, a freed or a foreign handle (no token is 0).
  JobPtr find(const ridges_job* handle) {
    std::lock_guard lock(mutex_);
    auto it = live_.find(reinterpret_cast<std::uintptr_t>(handle));
    return it == live_.end() ? nullptr : it->second;
  }
  JobPtr take(const ridges_job* handle) {
    std::lock_guard lock(mutex_);
    auto it = live_.find(reinterpret_cast<std::uintptr_t>(handle));
    if (it == live_.end()) return nullptr;
    JobPtr job = std::move(it->second);
    live_.erase(it);
    return job;
  }

 private:
  // Tokens look like aligned pointers (callers may keep them in pointer-typed slots).
  static constexpr std::uintptr_t kStride = 16;
  std::mutex mutex_;
  std::unordered_map<std::uintptr_t, JobPtr> live_;
  std::uintptr_t next_ = 0x100000;
};

JobTable& jobs() {
  static JobTable* table = new JobTable;  // never destroyed: jobs may be freed at exit
  return *table;
}

constexpr const char* kNotAJob =
    "not a live job handle (freed already, or not from ridges_job_start_*)";

JobPtr live_job(const ridges_job* handle) {
  if (!handle) throw ridges::Error("null job");
  JobPtr job = jobs().find(handle);
  if (!job) throw ridges::Error(kNotAJob);
  return job;
}

template <typename Build>
int start_job(ridges_job** job, Build&& build);

}  // namespace

namespace {

// The start functions' common part: *job is NULL unless `build` fills a request from checked
// arguments and the job starts.
template <typename Build>
int start_job(ridges_job** job, Build&& build) {
  if (job) *job = nullptr;
  return guarded([&] {
    if (!job) throw ridges::Error("null argument");
    ridges::RunRequest request;
    build(request);
    ridges::validate_run_request(request);  // before a thread starts
    *job = jobs().add(std::make_shared<ridges::capi::Job>(std::move(request)));
  });
}

// The finished job's result; `held` keeps the job alive while the caller reads it.
const ridges::RunResult& finished(const ridges_job* handle, JobPtr& held) {
  held = live_job(handle);
  switch (held->state()) {
    case ridges::capi::JobState::Running:
      throw ridges::Error("the job is still running");
    case ridges::capi::JobState::Done:
      return *held->result();
    default:
      throw ridges::Error("the job has no result: " + held->error());
  }
}

// The ABI's enums are the C++ enums' values.
static_assert(RIDGES_HYPERBOLIC == static_cast<int>(ridges::PointClass::Hyperbolic));
static_assert(RIDGES_END_LIMIT == static_cast<int>(ridges::EndReason::Limit));
static_assert(RIDGES_END_JUNCTION == static_cast<int>(ridges::EndReason::Junction));
static_assert(RIDGES_DEGENERATE_UMBILIC == static_cast<int>(ridges::UmbilicKind::Degenerate));
static_assert(RIDGES_MONSTAR == static_cast<int>(ridges::UmbilicKind::Monstar));

template <typename T, typename V>
void put(T* out, std::size_t i, V value) {
  if (out) out[i] = static_cast<T>(value);
}

}  // namespace

extern "C" {

int ridges_abi_version(void) {
  return RIDGES_ABI_VERSION;
}

const char* ridges_version_string(void) {
  return RIDGES_VERSION_STRING;
}

const char* ridges_last_error(void) {
  return last_error.c_str();
}

int ridges_probe_polynomial(const char* polynomial, const double box[6], double iso, int interior,
                            const double* points, size_t count, double* out) {
  return guarded([&] {
    if (!polynomial || !box || (count > 0 && (!points || !out)))
      throw ridges::Error("null argument");
    ridges::SourceSpec spec;
    spec.polynomial = polynomial;
    spec.box = ridges::Box{{box[0], box[2], box[4]}, {box[1], box[3], box[5]}};
    spec.iso = iso;
    spec.interior = to_interior(interior);
    std::vector<ridges::Vec3> starts(count);
    for (size_t i = 0; i < count; ++i)
      starts[i] = {points[3 * i], points[3 * i + 1], points[3 * i + 2]};
    const std::vector<ridges::ProbeSample> samples =
        ridges::probe_points(ridges::load_source(spec), starts);
    std::vector<double> values;
    values.reserve(count * RIDGES_PROBE_STRIDE);
    for (const ridges::ProbeSample& s : samples) {
      const ridges::MongeJet& m = s.jet;
      const ridges::Vec3 p = s.position;
      const double row[RIDGES_PROBE_STRIDE] = {
          p.x,    p.y,    p.z,    s.normal.x, s.normal.y, s.normal.z, m.k1,   m.k2,   s.t1.x,
          s.t1.y, s.t1.z, s.t2.x, s.t2.y,     s.t2.z,     m.phi1,     m.phi2, m.P1,   m.P2,
          m.b[0], m.b[1], m.b[2], m.b[3],     m.c[0],     m.c[1],     m.c[2], m.c[3], m.c[4]};
      values.insert(values.end(), row, row + RIDGES_PROBE_STRIDE);
    }
    std::copy(values.begin(), values.end(), out);
  });
}

int ridges_setting_range(const char* name, double* lo, double* hi, int* open) {
  return guarded([&] {
    if (!name) throw ridges::Error("null argument");
    const std::optional<ridges::SettingRange> r = ridges::setting_range(name);
    if (!r) throw ridges::Error(std::string("no setting named '") + name + "'");
    if (lo) *lo = r->lo;
    if (hi) *hi = r->hi;
    if (open) *open = r->open ? 1 : 0;
  });
}

void ridges_params_init(ridges_params* p) {
  if (!p) return;
  *p = ridges_params{};
  p->struct_size = sizeof(ridges_params);
  p->curvatures = RIDGES_MAX_RIDGES | RIDGES_MIN_RIDGES;
  const ridges::ExtractionOptions e;
  const ridges::SourceSpec s;
  p->has_iso = 0;
  p->iso = 0;
  p->interior = RIDGES_INTERIOR_DEFAULT;
  p->resolution = s.resolution;
  p->degree = s.degree;
  p->tolerance = e.tolerance;
  p->max_step = e.max_step;
  p->max_turn = e.max_turn;
  p->seed_spacing = e.seed_spacing;
  p->min_length = e.min_length;
  p->min_strength = e.min_strength;
  p->flat_curvature = -1;
  p->threads = e.threads;
  p->surface_mesh = 0;
  p->smoothing = s.smoothing;
  p->scale = s.scale;
  p->min_confidence = e.min_confidence;
  p->seed_confidence = e.seed_confidence;
}

int ridges_job_start_mesh(const float* xyz, size_t vertex_count, const int* triangles,
                          size_t triangle_count, const double* m, const ridges_params* params,
                          ridges_job** job) {
  return start_job(job, [&](ridges::RunRequest& request) {
    if ((vertex_count > 0 && !xyz) || (triangle_count > 0 && !triangles))
      throw ridges::Error("null argument");
    // Indices are 32-bit; 3 * count must not wrap around before anything is copied.
    constexpr size_t kMaxElements = static_cast<size_t>(INT32_MAX);
    if (vertex_count > kMaxElements || triangle_count > kMaxElements)
      throw ridges::Error("the mesh has more than 2^31 - 1 vertices or triangles");
    const ridges_params p = checked_params(params);
    request = request_from(p, spec_from(p));
    ridges::TriangleMesh mesh;
    mesh.xyz.assign(xyz, xyz + 3 * vertex_count);
    mesh.faces.assign(triangles, triangles + 3 * triangle_count);
    request.mesh = std::move(mesh);
    if (m) request.placement = ridges::Placement::from_rows(m);
  });
}

int ridges_job_start_file(const char* path, const char* grid, const double* world_matrix,
                          const ridges_params* params, ridges_job** job) {
  return start_job(job, [&](ridges::RunRequest& request) {
    if (!path) throw ridges::Error("null argument");
    if (!*path) throw ridges::Error("empty file path");
    const ridges_params p = checked_params(params);
    ridges::SourceSpec spec = spec_from(p);
    spec.path = path;
    if (grid) spec.grid = grid;
    request = request_from(p, std::move(spec));
    if (world_matrix) request.placement = ridges::Placement::from_rows(world_matrix);
  });
}

int ridges_job_start_polynomial(const char* polynomial, const double box[6],
                                const ridges_params* params, ridges_job** job) {
  return start_job(job, [&](ridges::RunRequest& request) {
    if (!polynomial || !box) throw ridges::Error("null argument");
    const ridges_params p = checked_params(params);
    ridges::SourceSpec spec = spec_from(p);
    spec.polynomial = polynomial;
    spec.box = ridges::Box{{box[0], box[2], box[4]}, {box[1], box[3], box[5]}};
    request = request_from(p, std::move(spec));
  });
}

int ridges_job_poll(const ridges_job* handle, double* progress, char* stage, size_t stage_size) {
  const JobPtr job = jobs().find(handle);
  if (!job) return -1;
  double fraction = 0;
  std::string name;
  job->progress(fraction, name);
  const int state = static_cast<int>(job->state());
  if (progress) *progress = state == RIDGES_JOB_DONE ? 1.0 : fraction;
  if (stage && stage_size > 0) {
    const size_t n = std::min(name.size(), stage_size - 1);
    std::copy(name.begin(), name.begin() + static_cast<std::ptrdiff_t>(n), stage);
    stage[n] = '\0';
  }
  return state;
}

void ridges_job_cancel(ridges_job* handle) {
  if (const JobPtr job = jobs().find(handle)) job->cancel();
}

int ridges_job_wait(ridges_job* handle) {
  const JobPtr job = jobs().find(handle);
  if (!job) return -1;
  return static_cast<int>(job->wait());
}

const char* ridges_job_error(const ridges_job* handle) {
  if (!handle) return "null job";
  const JobPtr job = jobs().find(handle);
  if (!job) return kNotAJob;
  if (job->state() == ridges::capi::JobState::Running) return "";
  // A copy: another thread may free the job the moment this returns.
  thread_local std::string text;
  text = job->error();
  return text.c_str();
}

int ridges_job_counts(const ridges_job* job, ridges_counts* counts) {
  return guarded([&] {
    if (!counts) throw ridges::Error("null argument");
    JobPtr held;
    const ridges::RunResult& run = finished(job, held);
    ridges_counts c{};
    c.ridges = run.result.ridges.size();
    for (const ridges::Ridge& r : run.result.ridges) c.points += r.points.size();
    c.umbilics = run.result.umbilics.size();
    if (run.surface) {
      c.surface_vertices = run.surface->vertices.size();
      c.surface_triangles = run.surface->triangles.size();
    }
    c.notices = run.notices.size();
    *counts = c;
  });
}

int ridges_job_domain(const ridges_job* job, double box[6], double* diagonal) {
  return guarded([&] {
    JobPtr held;
    const ridges::Box& d = finished(job, held).domain;
    if (box) {
      const double values[6] = {d.lo.x, d.hi.x, d.lo.y, d.hi.y, d.lo.z, d.hi.z};
      std::copy(values, values + 6, box);
    }
    if (diagonal) *diagonal = d.diagonal();
  });
}

int ridges_job_fetch(const ridges_job* job, const ridges_buffers* b) {
  return guarded([&] {
    if (!b) throw ridges::Error("null argument");
    JobPtr held;
    const ridges::RunResult& run = finished(job, held);
    std::size_t p = 0;
    for (std::size_t r = 0; r < run.result.ridges.size(); ++r) {
      const ridges::Ridge& ridge = run.result.ridges[r];
      put(b->offsets, r, p);
      put(b->curvature, r, ridge.curvature == ridges::Curvature::Max ? 0 : 1);
      put(b->closed, r, ridge.closed ? 1 : 0);
      put(b->ends, 2 * r, ridge.ends[0]);
      put(b->ends, 2 * r + 1, ridge.ends[1]);
      put(b->length, r, ridge.length);
      put(b->strength, r, ridge.strength);
      put(b->sharpness, r, ridge.sharpness);
      put(b->ridge_confidence, r, ridge.confidence);
      for (std::size_t i = 0; i < ridge.points.size(); ++i, ++p) {
        put(b->points, 3 * p, ridge.points[i].x);
        put(b->points, 3 * p + 1, ridge.points[i].y);
        put(b->points, 3 * p + 2, ridge.points[i].z);
        put(b->point_class, p, ridge.point_class[i]);
        put(b->k1, p, ridge.k1[i]);
        put(b->k2, p, ridge.k2[i]);
        put(b->residual, p, ridge.residual[i]);
        put(b->confidence, p, ridge.point_confidence[i]);
      }
    }
    put(b->offsets, run.result.ridges.size(), p);
    for (std::size_t u = 0; u < run.result.umbilics.size(); ++u) {
      const ridges::Umbilic& um = run.result.umbilics[u];
      put(b->umbilic_position, 3 * u, um.position.x);
      put(b->umbilic_position, 3 * u + 1, um.position.y);
      put(b->umbilic_position, 3 * u + 2, um.position.z);
      put(b->umbilic_index, u, um.index);
      put(b->umbilic_kind, u, um.kind);
      put(b->umbilic_ridges, u, um.ridges);
      put(b->umbilic_k, u, um.k);
      put(b->umbilic_confidence, u, um.confidence);
    }
    if (run.surface) {
      for (std::size_t v = 0; v < run.surface->vertices.size(); ++v) {
        put(b->surface_vertices, 3 * v, run.surface->vertices[v].x);
        put(b->surface_vertices, 3 * v + 1, run.surface->vertices[v].y);
        put(b->surface_vertices, 3 * v + 2, run.surface->vertices[v].z);
      }
      for (std::size_t t = 0; t < run.surface->triangles.size(); ++t)
        for (int k = 0; k < 3; ++k)
          put(b->surface_triangles, 3 * t + k, run.surface->triangles[t][k]);
    }
  });
}

const char* ridges_job_notice(const ridges_job* handle, size_t i) {
  const JobPtr job = jobs().find(handle);
  if (!job || job->state() != ridges::capi::JobState::Done) return nullptr;
  const std::vector<std::string>& notices = job->result()->notices;
  if (i >= notices.size()) return nullptr;
  thread_local std::string text;  // a copy, as in ridges_job_error
  text = notices[i];
  return text.c_str();
}

int ridges_job_write_json(const ridges_job* job, const char* path) {
  return guarded([&] {
    if (!path) throw ridges::Error("null argument");
    JobPtr held;
    const ridges::RunResult& run = finished(job, held);
    ridges::write_text_file(path, ridges::run_result_json(run).dump(1) + "\n");
  });
}

void ridges_job_free(ridges_job* handle) {
  if (!handle) return;
  JobPtr job = jobs().take(handle);
  if (!job) {
    last_error = kNotAJob;  // a second free, or a foreign pointer: refused, nothing touched
    return;
  }
  job->cancel();  // a call still holding it (wait) returns; the last holder joins (~Job)
}

}  // extern "C"
