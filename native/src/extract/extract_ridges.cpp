#include "ridges/extract/extract_ridges.hpp"

#include <tbb/global_control.h>
#include <tbb/info.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>

#include "ridges/error.hpp"
#include "ridges/extract/classification.hpp"
#include "ridges/extract/confidence.hpp"
#include "ridges/extract/input_proximity.hpp"
#include "ridges/extract/non_generic.hpp"
#include "ridges/extract/seeds.hpp"
#include "ridges/extract/surface_cells.hpp"
#include "ridges/extract/surface_extent.hpp"
#include "ridges/extract/tracing.hpp"
#include "ridges/extract/umbilics.hpp"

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

// Every stage's options from the user's: lengths are fractions of the domain diagonal, 0 means
// automatic: steps and seed spacing follow the knot spacing and the size of the surface
// (kExtentSizeFactor times its extent's diagonal, at most the domain's: one that fills its box
// keeps the domain's lengths, one in a box 100 times its size still gets its seeds). The curvatures
// each stage works on are set once the seeds have shown whether the surface is generic.
struct StagePlan {
  double diagonal = 1, seed_spacing = 0;
  SeedOptions seeds;
  UmbilicOptions umbilics;
  TracingOptions tracing;
};

StagePlan plan_stages(const BSplineField& field, const Box& extent,
                      const ExtractionOptions& options) {
  StagePlan plan;
  const double diagonal = plan.diagonal = field.domain().diagonal();
  const double size = automatic_size(field.domain(), extent);
  const double knot_span = smallest_knot_span(field);
  const double max_step =
      options.max_step > 0 ? options.max_step * diagonal : std::min(size / 150, 2 * knot_span);
  plan.seed_spacing =
      options.seed_spacing > 0 ? options.seed_spacing * diagonal : std::min(size / 96, knot_span);
  const double flat_curvature = options.flat_curvature / diagonal;
  const bool wanted[2] = {options.max_ridges, options.min_ridges};

  SeedOptions& seeds = plan.seeds;
  seeds.spacing = plan.seed_spacing;
  if (size < diagonal) seeds.extent = extent;  // else the lattice of the whole cells, as ever
  seeds.diagonal = diagonal;
  seeds.flat_curvature = flat_curvature;
  std::copy(wanted, wanted + 2, seeds.curvature);

  TraceSettings trace;
  trace.diagonal = diagonal;
  trace.max_step = max_step;
  trace.min_step = 1e-4 * max_step;
  trace.max_turn = options.max_turn;
  trace.tolerance = options.tolerance;
  trace.umbilic_radius = 2 * max_step;
  trace.junction_radius = 0.05 * max_step;
  trace.flat_curvature = flat_curvature;
  trace.max_points = options.max_points_per_ridge;

  UmbilicOptions& umbilics = plan.umbilics;
  umbilics.merge_radius = 1e-7 * diagonal;
  umbilics.radius = trace.umbilic_radius;
  umbilics.flat_curvature = flat_curvature;
  umbilics.trace = trace;

  plan.tracing.trace = trace;
  plan.tracing.seed_spacing = plan.seed_spacing;
  return plan;
}

// Where each stage starts, as a fraction of the whole run: tracing is most of the time.
constexpr double kSeedsStart = 0.05, kUmbilicsStart = 0.35, kTracingStart = 0.45,
                 kTracingEnd = 0.98;

}  // namespace

ExtractionResult extract_ridges(const Surface& surface, const ExtractionOptions& options,
                                const RunControl& control) {
  if (!surface.field) throw Error("surface has no field");
  if (!std::isfinite(surface.iso)) throw Error("the isovalue is not finite");
  const auto start = Clock::now();
  ExtractionResult result;
  ExtractionStats& stats = result.stats;
  StageTimer timer(stats);
  const int threads = options.threads > 0 ? options.threads : tbb::info::default_concurrency();
  tbb::global_control limit(tbb::global_control::max_allowed_parallelism, threads);
  stats.threads = threads;

  control.report("cells", 0);
  result.cells = find_surface_cells(surface, control.part(0, kSeedsStart));
  stats.cells_total = result.cells.total;
  stats.cells_retained = static_cast<long long>(result.cells.retained.size());
  result.surface_extent = surface_extent(surface, result.cells);
  StagePlan plan = plan_stages(*surface.field, result.surface_extent, options);
  timer.stage("cells");

  control.report("seeds", kSeedsStart);
  const ConfidenceModel model = confidence_model(options);
  if (!model.exact()) plan.seeds.curvature_noise = model.curvature_noise();
  plan.seeds.gradient_floor =
      1e-9 * (result.cells.field_max - result.cells.field_min) / plan.diagonal;
  const SeedSet seeds =
      find_seeds(surface, result.cells, plan.seeds, control.part(kSeedsStart, kUmbilicsStart));
  stats.seed_cells = seeds.sub_cells;
  stats.surface_samples = seeds.surface_samples;
  stats.zero_gradient_samples = seeds.zero_gradient_samples;
  stats.umbilic_like_samples = seeds.umbilic_like_samples;
  timer.stage("seeds");

  const GenericityCheck generic = check_genericity(seeds, plan.seeds.curvature);
  stats.non_generic = generic.non_generic;
  stats.notes = generic.notes;
  if (stats.zero_gradient_samples > 0)
    stats.notes.push_back(std::to_string(stats.zero_gradient_samples) + " of " +
                          std::to_string(stats.surface_samples) +
                          " surface samples have (numerically) zero gradient and were skipped");
  std::copy(generic.trace, generic.trace + 2, plan.umbilics.curvature);
  std::copy(generic.trace, generic.trace + 2, plan.tracing.curvature);

  control.report("umbilics", kUmbilicsStart);
  UmbilicStageResult umbilics;
  if (!generic.non_generic || generic.trace[0] || generic.trace[1])
    umbilics = find_umbilics(surface, seeds.umbilics, plan.umbilics,
                             control.part(kUmbilicsStart, kTracingStart));
  stats.seeds["umbilic"] = static_cast<long long>(umbilics.umbilics.size());
  timer.stage("umbilics");

  // Umbilics the noise could make neither end ridges nor start them
  // (ExtractionOptions::ending_umbilic_confidence). Those off the input do: they are the fit's
  // (a rounded corner's), and their rays lead onto the input (tracing.cpp).
  const auto ends_ridges = [&](const Umbilic& u) {
    return options.ending_umbilic_confidence <= 0 ||
           model.umbilic_confidence(u) >= options.ending_umbilic_confidence;
  };
  const UmbilicStageResult ending = umbilics_where(umbilics, ends_ridges);
  stats.seeds["umbilic-ray"] = static_cast<long long>(ending.rays.size());
  control.report("tracing", kTracingStart);
  plan.tracing.confidence = model;
  // Half the filter: a ridge shown is above it on average, so it has points above half of it,
  // and seeds there (camel: tracing 2.16 -> 1.38 s, 99.4-100 % of the ridge length the same; at
  // 0.8 of the filter 99.2 %, 1.29 s).
  plan.tracing.skip_seeds_below =
      options.seed_confidence >= 0 ? options.seed_confidence : 0.5 * options.min_confidence;
  TracingResult traced =
      trace_ridges(surface, seeds, ending, plan.tracing, control.part(kTracingStart, kTracingEnd));
  stats.seeds["critical-point"] = traced.critical_points;
  stats.seeds["crossing"] = traced.crossings;
  stats.seeds_dropped = traced.dropped;
  stats.seeds_below_confidence = traced.skipped;
  timer.stage("tracing");

  control.report("classification", kTracingEnd);
  for (std::vector<Ridge>& ridges : traced.ridges) classify_ridges(ridges, plan.diagonal);
  timer.stage("classification");

  for (std::vector<Ridge>& ridges : traced.ridges)
    stats.ridges_off_input += assess_ridges(ridges, model, plan.diagonal);
  stats.umbilics_off_input = assess_umbilics(umbilics.umbilics, model);
  if (stats.ridges_off_input + stats.umbilics_off_input > 0) {
    char radius[32];
    std::snprintf(radius, sizeof radius, "%.3g", options.input->radius());
    stats.notes.push_back(
        std::to_string(stats.ridges_off_input) + " ridges and " +
        std::to_string(stats.umbilics_off_input) + " umbilics are in part farther than " + radius +
        " from the input" +
        (options.input->boundary_edges() > 0 ? " or nearer than that to its boundary" : "") +
        ", where the fitted surface is not the input's (a sheet of the fit's own, a rounded "
        "corner, past a hole's or a sheet's edge): confidence 0 there");
  }
  timer.stage("confidence");

  // The user's filters, in the user's units.
  for (std::vector<Ridge>& ridges : traced.ridges)
    for (Ridge& r : ridges) {
      if (r.points.size() < 2) continue;
      if (r.length < options.min_length * plan.diagonal || r.strength < options.min_strength)
        continue;
      if (r.confidence < options.min_confidence) {
        ++stats.ridges_below_confidence;
        continue;
      }
      result.ridges.push_back(std::move(r));
    }
  for (Umbilic& u : umbilics.umbilics) {
    if (u.confidence < options.min_confidence) {
      ++stats.umbilics_below_confidence;
      continue;
    }
    result.umbilics.push_back(u);
  }
  timer.stage("finish");
  stats.seconds = std::chrono::duration<double>(Clock::now() - start).count();
  control.report("done", 1);
  return result;
}

}  // namespace ridges
