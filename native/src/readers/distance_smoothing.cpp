#include "distance_smoothing.hpp"

#include <openvdb/tools/Filter.h>

#include "vdb_interrupter.hpp"

namespace ridges {

int smoothing_passes(const SourceSpec& spec, SourceKind kind) {
  return spec.smoothing < 0 ? source_defaults(kind).smoothing : spec.smoothing;
}

void smooth_distance(openvdb::FloatGrid& grid, int passes, int width, const RunControl& control) {
  control.check();
  if (passes == 0) return;
  // A plain Gaussian (no renormalisation): near the surface the filtered distance stays a
  // distance to first order, and OpenVDB's level-set tracker would not stop when cancelled.
  VdbInterrupter stop(control, "smoothing");
  openvdb::tools::Filter<openvdb::FloatGrid> filter(grid, &stop);
  for (int i = 0; i < passes; ++i) {
    filter.gaussian(width);
    control.check();
  }
}

}  // namespace ridges
