// The C ABI: every entry point catches everything, so no exception crosses into the caller.
#include <algorithm>
#include <optional>
#include <string>
#include <vector>

#include "ridges/error.hpp"
#include "ridges/monge_jet.hpp"
#include "ridges/ridges.h"
#include "ridges/sources/load_source.hpp"
#include "ridges/surface_projection.hpp"

namespace {

thread_local std::string last_error;

template <typename Body>
int guarded(Body&& body) {
  try {
    body();
    last_error.clear();
    return RIDGES_OK;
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
    const ridges::LoadedSource source = ridges::load_source(spec);
    std::vector<double> values;
    values.reserve(count * RIDGES_PROBE_STRIDE);
    for (size_t i = 0; i < count; ++i) {
      const ridges::Vec3 start{points[3 * i], points[3 * i + 1], points[3 * i + 2]};
      ridges::ProjectionResult r = ridges::try_project_to_surface(source.surface, start);
      if (!r.point) throw ridges::Error("point " + std::to_string(i) + ": " + r.failure);
      const ridges::MongeJet m = ridges::monge_jet_at(source.surface, *r.point);
      const ridges::Vec3 p = *r.point;
      const double row[RIDGES_PROBE_STRIDE] = {
          p.x,    p.y,    p.z,    m.normal.x, m.normal.y, m.normal.z, m.k1,   m.k2,   m.t1.x,
          m.t1.y, m.t1.z, m.t2.x, m.t2.y,     m.t2.z,     m.phi1,     m.phi2, m.P1,   m.P2,
          m.b[0], m.b[1], m.b[2], m.b[3],     m.c[0],     m.c[1],     m.c[2], m.c[3], m.c[4]};
      values.insert(values.end(), row, row + RIDGES_PROBE_STRIDE);
    }
    std::copy(values.begin(), values.end(), out);
  });
}

}  // extern "C"
