// One extraction from input to finished result, as every front end runs it: load the source,
// extract, move the result to world coordinates, optionally mesh the isosurface, describe the
// run for the JSON result. The CLI and the C ABI's jobs both call this.
#pragma once

#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "ridges/extract/extraction_options.hpp"
#include "ridges/extract/ridge_types.hpp"
#include "ridges/io/result_files.hpp"
#include "ridges/sources/load_source.hpp"
#include "ridges/sources/mesh_source.hpp"
#include "ridges/sources/surface_mesh.hpp"

namespace ridges {

struct RunRequest {
  SourceSpec spec;                   // a file or a polynomial; for `mesh`, its resolution etc.
  std::optional<TriangleMesh> mesh;  // an in-memory mesh (world coordinates) instead of spec.path
  ExtractionOptions options;         // options.cancel and options.progress are honoured
  std::optional<double> flat_curvature;  // unset: the source's suggestion
  bool surface_mesh = false;             // also mesh the isosurface (world coordinates)
};

struct RunResult {
  ExtractionResult result;             // in world coordinates
  std::vector<std::string> notices;    // the source's notices, then the extraction's notes
  std::optional<SurfaceMesh> surface;  // when asked for, in world coordinates
  Json source;                         // the JSON result's "source" and "parameters"
  Json parameters;
};

// Throws ridges::Error for bad input and ridges::Cancelled when options.cancel is set.
RunResult run_extraction(const RunRequest& request);

// The JSON result document (DESIGN.md section 6).
Json run_result_json(const RunResult& run);

// Sample spacing for the isosurface mesh: the knot spacing (a polynomial's single patch:
// diagonal / 128).
double surface_mesh_spacing(const BSplineField& field);

}  // namespace ridges
