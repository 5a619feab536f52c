#include "ridges/extract/extract_ridges.hpp"

#include <tbb/global_control.h>
#include <tbb/info.h>
#include <tbb/parallel_for.h>
#include <tbb/task_group.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <memory>

#include "ridges/error.hpp"
#include "ridges/extract/cancel.hpp"
#include "ridges/extract/ridge_tracer.hpp"
#include "ridges/extract/seeds.hpp"
#include "ridges/extract/surface_cells.hpp"
#include "ridges/extract/umbilics.hpp"
#include "ridges/surface_projection.hpp"

namespace ridges {

namespace {

using Clock = std::chrono::steady_clock;

class StageTimer {
 public:
  explicit StageTimer(ExtractionStats& stats) : stats_(stats), last_(Clock::now()) {}
  void stage(const char* name) {
    const auto now = Clock::now();
    stats_.stages.emplace_back(name, std::chrono::duration<double>(now - last_).count());
    last_ = now;
  }

 private:
  ExtractionStats& stats_;
  Clock::time_point last_;
};

void validate(const ExtractionOptions& o) {
  if (!(o.tolerance > 0 && o.tolerance < 1)) throw Error("tolerance must be in (0, 1)");
  if (!(o.max_step >= 0) || !(o.seed_spacing >= 0)) throw Error("step sizes must be >= 0");
  if (!(o.max_turn > 0 && o.max_turn < 1)) throw Error("max_turn must be in (0, 1) radians");
  if (!(o.flat_curvature >= 0)) throw Error("flat_curvature must be >= 0");
  if (!(o.min_length >= 0) || !(o.min_strength >= 0))
    throw Error("minimum length and strength must be >= 0");
  if (!o.max_ridges && !o.min_ridges) throw Error("no curvature selected (max, min or both)");
  if (o.threads < 0) throw Error("threads must be >= 0");
  if (o.max_points_per_ridge < 2) throw Error("max_points_per_ridge must be >= 2");
}

double smallest_knot_span(const BSplineField& f) {
  double span = INFINITY;
  for (int a = 0; a < 3; ++a) {
    const KnotVector& kv = f.knots(a);
    for (int c = 0; c < kv.num_cells(); ++c) {
      const int s = kv.cell_span(c);
      span = std::min(span, kv.knots()[s + 1] - kv.knots()[s]);
    }
  }
  return span;
}

// Umbilics found from several loops are the same point: merge those closer than `radius`.
std::vector<Vec3> merge_points(const std::vector<Vec3>& points, double radius) {
  std::vector<Vec3> out;
  PointGrid kept(radius);
  for (const Vec3& p : points) {
    bool seen = false;
    kept.for_each_within(p, radius, [&](int, Vec3) { seen = true; });
    if (seen) continue;
    kept.add(p, static_cast<int>(out.size()));
    out.push_back(p);
  }
  return out;
}

// Stage fractions of the whole run, for progress reports: tracing is most of the time.
constexpr double kSeedsStart = 0.05, kUmbilicsStart = 0.35, kTracingStart = 0.45,
                 kTracingEnd = 0.98;

struct RaySeed {
  Curvature curvature;
  RidgeJet jet;
  Vec3 direction;
  std::size_t umbilic;
};

}  // namespace

ExtractionResult extract_ridges(const Surface& surface, const ExtractionOptions& options) {
  validate(options);
  if (!surface.field) throw Error("surface has no field");
  if (!std::isfinite(surface.iso)) throw Error("the isovalue is not finite");
  const auto start = Clock::now();
  ExtractionResult result;
  ExtractionStats& stats = result.stats;
  StageTimer timer(stats);
  const int threads = options.threads > 0 ? options.threads : tbb::info::default_concurrency();
  tbb::global_control limit(tbb::global_control::max_allowed_parallelism, threads);
  stats.threads = threads;
  auto report = [&](const char* stage, double fraction) {
    if (options.progress) options.progress(stage, fraction);
  };
  report("cells", 0);

  const BSplineField& field = *surface.field;
  const double diagonal = field.domain().diagonal();
  const double knot_span = smallest_knot_span(field);
  const double max_step =
      options.max_step > 0 ? options.max_step * diagonal : std::min(diagonal / 150, 2 * knot_span);
  const double seed_spacing = options.seed_spacing > 0 ? options.seed_spacing * diagonal
                                                       : std::min(diagonal / 96, knot_span);

  // 1. Cells that hold the surface.
  const SurfaceCells cells = find_surface_cells(surface, options.cancel);
  stats.cells_total = cells.total;
  stats.cells_retained = static_cast<long long>(cells.retained.size());
  timer.stage("cells");
  report("seeds", kSeedsStart);

  // 2. Seeds on a sampling of the surface.
  SeedOptions seed_options;
  seed_options.spacing = seed_spacing;
  seed_options.diagonal = diagonal;
  seed_options.gradient_floor = 1e-9 * (cells.field_max - cells.field_min) / diagonal;
  seed_options.flat_curvature = options.flat_curvature / diagonal;
  seed_options.curvature[0] = options.max_ridges;
  seed_options.curvature[1] = options.min_ridges;
  seed_options.cancel = options.cancel;
  SeedSet seeds = find_seeds(surface, cells, seed_options);
  stats.seed_cells = seeds.sub_cells;
  stats.surface_samples = seeds.samples;
  stats.zero_gradient_points = seeds.zero_gradient;
  stats.degenerate_samples = seeds.umbilic_like;
  timer.stage("seeds");
  report("umbilics", kUmbilicsStart);

  // Non-generic surfaces: umbilic everywhere (spheres), or a ridge everywhere (tori and every
  // surface of revolution). Their seeds are noise; say so and trace nothing from them.
  const double samples = std::max<long long>(1, seeds.samples);
  bool trace_curvature[2] = {options.max_ridges, options.min_ridges};
  if (seeds.umbilic_like > 0.5 * samples) {
    stats.non_generic = true;
    stats.notes.push_back("non-generic surface: k1 = k2 on most of it (umbilic everywhere)");
    trace_curvature[0] = trace_curvature[1] = false;
  }
  for (int c = 0; c < 2; ++c)
    if (seeds.ridge_everywhere[c] > 0.5 * samples && !stats.non_generic) {
      stats.non_generic = true;
      stats.notes.push_back(std::string("non-generic surface: phi") + (c == 0 ? "1" : "2") +
                            " = 0 on most of it (every point lies on a " +
                            (c == 0 ? "max" : "min") + " ridge)");
    }
  for (int c = 0; c < 2; ++c)
    if (seeds.ridge_everywhere[c] > 0.5 * samples) trace_curvature[c] = false;
  if (stats.zero_gradient_points > 0)
    stats.notes.push_back(std::to_string(stats.zero_gradient_points) + " of " +
                          std::to_string(stats.surface_samples) +
                          " surface samples have (numerically) zero gradient and were skipped");

  // 3. Umbilics: merged, classified, with the directions of the ridges through them.
  const double umbilic_radius = 2 * max_step;
  if (!stats.non_generic || trace_curvature[0] || trace_curvature[1]) {
    const std::vector<Vec3> found = merge_points(seeds.umbilics, 1e-7 * diagonal);
    result.umbilics.resize(found.size());
    tbb::parallel_for(std::size_t{0}, found.size(), [&](std::size_t i) {
      check_cancel(options.cancel);
      result.umbilics[i] = classify_umbilic(surface, found[i], 0.5 * umbilic_radius);
    });
    // Umbilics of flat regions are noise.
    const double flat = options.flat_curvature / diagonal;
    std::erase_if(result.umbilics, [&](const Umbilic& u) { return std::abs(u.k) < flat; });
  }
  std::vector<RaySeed> rays;
  TraceSettings base;
  base.diagonal = diagonal;
  base.max_step = max_step;
  base.min_step = 1e-4 * max_step;
  base.max_turn = options.max_turn;
  base.tolerance = options.tolerance;
  base.umbilic_radius = umbilic_radius;
  base.junction_radius = 0.05 * max_step;
  base.flat_curvature = options.flat_curvature / diagonal;
  base.max_points = options.max_points_per_ridge;
  base.cancel = options.cancel;
  SegmentIndex empty(max_step);
  const UmbilicSet umbilic_set(result.umbilics, umbilic_radius);
  // Where the ridges leave each umbilic (in parallel; kept in umbilic order).
  std::vector<std::vector<RaySeed>> rays_of(result.umbilics.size());
  tbb::parallel_for(std::size_t{0}, result.umbilics.size(), [&](std::size_t ui) {
    check_cancel(options.cancel);
    const Umbilic& u = result.umbilics[ui];
    for (const UmbilicRay& ray : umbilic_rays(surface, u.position, umbilic_radius)) {
      if (!trace_curvature[ray.curvature == Curvature::Max ? 0 : 1]) continue;
      TraceSettings ts = base;
      ts.curvature = ray.curvature;
      RidgeTracer probe(surface, ts, umbilic_set, empty);
      std::optional<RidgeJet> r = probe.correct(ray.point, ray.orient);
      if (r && norm(r->position - ray.point) < 0.3 * umbilic_radius)
        rays_of[ui].push_back({ray.curvature, *r, normalized(r->position - u.position), ui});
    }
  });
  for (const auto& list : rays_of) rays.insert(rays.end(), list.begin(), list.end());
  stats.seeds["umbilic-ray"] = static_cast<long long>(rays.size());
  stats.seeds["umbilic"] = static_cast<long long>(result.umbilics.size());
  timer.stage("umbilics");
  report("tracing", kTracingStart);

  // 4. Tracing: max and min ridges are independent, so they run side by side. Within one
  // curvature, seeds are taken in order and one on an already traced ridge is dropped.
  std::vector<Ridge> traced[2];
  long long dropped[2] = {0, 0}, critical[2] = {0, 0}, crossing[2] = {0, 0};
  // Progress counts seeds taken, over all curvatures traced.
  std::size_t seeds_total = 0;
  for (int c = 0; c < 2; ++c)
    if (trace_curvature[c]) seeds_total += rays.size() + seeds.critical_points.size();
  if (trace_curvature[0] || trace_curvature[1]) seeds_total += seeds.crossings.size();
  std::atomic<std::size_t> seeds_taken{0};
  auto seed_taken = [&] {
    const std::size_t n = ++seeds_taken;
    if (n % 64 == 0 && seeds_total > 0)
      report("tracing", kTracingStart + (kTracingEnd - kTracingStart) *
                                            std::min(1.0, double(n) / double(seeds_total)));
  };
  auto trace_curvature_ridges = [&](int c) {
    const Curvature curvature = c == 0 ? Curvature::Max : Curvature::Min;
    TraceSettings ts = base;
    ts.curvature = curvature;
    SegmentIndex index(max_step);
    RidgeTracer tracer(surface, ts, umbilic_set, index);
    const double drop_radius = 0.1 * max_step;
    // Seeds within an umbilic's snapping radius belong to the ridges traced out of it.
    auto near_umbilic = [&](Vec3 p) {
      bool near = false;
      umbilic_set.for_each_within(p, umbilic_radius, [&](const Umbilic&) { near = true; });
      return near;
    };
    auto keep = [&](Ridge&& r) {
      index.add_polyline(r.points, static_cast<int>(traced[c].size()));
      traced[c].push_back(std::move(r));
    };
    for (const RaySeed& ray : rays) {
      seed_taken();
      if (ray.curvature != curvature) continue;
      if (index.distance(ray.jet.position, drop_radius) < drop_radius) {
        ++dropped[c];
        continue;
      }
      keep(tracer.trace(ray.jet, ray.direction, &result.umbilics[ray.umbilic]));
    }
    for (const CriticalPointSeed& cp : seeds.critical_points) {
      seed_taken();
      if (cp.curvature != curvature) continue;
      ++critical[c];
      std::optional<RidgeJet> r = tracer.correct(cp.position, Vec3{1, 0, 0});
      if (!r || near_umbilic(r->position) ||
          index.distance(r->position, drop_radius) < drop_radius) {
        ++dropped[c];
        continue;
      }
      keep(tracer.trace(*r, r->t));
    }
    for (const CrossingSeed& cs : seeds.crossings) {
      if (cs.curvature != curvature) continue;
      seed_taken();
      ++crossing[c];
      check_cancel(options.cancel);
      // Cheap test first: a seed bracket already on a traced ridge.
      if (index.distance(cs.a, 0.5 * seed_spacing) < norm(cs.b - cs.a) &&
          index.distance(0.5 * (cs.a + cs.b), drop_radius) < drop_radius) {
        ++dropped[c];
        continue;
      }
      // Regula falsi for phi = 0 between the two samples, then Newton.
      double lo = 0, hi = 1, flo = cs.phi_a, fhi = cs.phi_b;
      Vec3 guess = 0.5 * (cs.a + cs.b);
      for (int it = 0; it < 8; ++it) {
        const double mid = (lo * fhi - hi * flo) / (fhi - flo);
        ProjectionResult pr = try_project_to_surface(surface, cs.a + mid * (cs.b - cs.a));
        if (!pr.point) break;
        guess = *pr.point;
        MongeJet m;
        if (!compute_monge_jet(field.evaluate(guess, 4), surface.interior, m)) break;
        const double phi = ridge_values(m, guess, curvature, &cs.orient).phi;
        if ((phi < 0) == (flo < 0)) {
          lo = mid;
          flo = phi;
        } else {
          hi = mid;
          fhi = phi;
        }
      }
      std::optional<RidgeJet> r = tracer.correct(guess, cs.orient);
      if (!r || norm(r->position - guess) > norm(cs.b - cs.a) || near_umbilic(r->position) ||
          index.distance(r->position, drop_radius) < drop_radius) {
        ++dropped[c];
        continue;
      }
      keep(tracer.trace(*r, r->t));
    }
  };
  tbb::task_group group;
  for (int c = 0; c < 2; ++c)
    if (trace_curvature[c]) group.run([&, c] { trace_curvature_ridges(c); });
  group.wait();
  stats.seeds["critical-point"] = critical[0] + critical[1];
  stats.seeds["crossing"] = crossing[0] + crossing[1];
  stats.seeds_dropped = dropped[0] + dropped[1];
  timer.stage("tracing");
  report("finish", kTracingEnd);

  // 5. Filters, in the user's units.
  for (int c = 0; c < 2; ++c)
    for (Ridge& r : traced[c]) {
      if (r.points.size() < 2) continue;
      if (r.length < options.min_length * diagonal || r.strength < options.min_strength) continue;
      result.ridges.push_back(std::move(r));
    }
  timer.stage("finish");
  stats.seconds = std::chrono::duration<double>(Clock::now() - start).count();
  report("done", 1);
  return result;
}

}  // namespace ridges
