// One extraction from input to finished result, as every front end runs it: validate, load the
// source, extract, place the result in the world, optionally mesh the isosurface. The CLI and
// the C ABI's jobs both call this; output/ turns its result into files.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "ridges/box.hpp"
#include "ridges/extract/extraction_options.hpp"
#include "ridges/extract/extraction_result.hpp"
#include "ridges/meshing/isosurface_mesh.hpp"
#include "ridges/readers/load_source.hpp"
#include "ridges/readers/mesh_files.hpp"
#include "ridges/run/placement.hpp"
#include "ridges/run_control.hpp"

namespace ridges {

struct RunRequest {
  SourceSpec spec;                     // a file or a polynomial; for `mesh`, its resolution etc.
  std::optional<TriangleMesh> mesh;    // an in-memory mesh instead of spec.path
  std::optional<Placement> placement;  // the caller's world matrix (placement.hpp)
  ExtractionOptions options;
  std::optional<double> flat_curvature;  // unset: the source's suggestion
  bool surface_mesh = false;             // also mesh the isosurface
};

// What was extracted from, as the JSON result's "source" describes it.
struct SourceInfo {
  std::string kind;  // polynomial, bspline-model, vdb, mesh, points, nrrd, nifti, raw
  double iso = 0;
  Interior interior = Interior::Below;
  std::string path, grid, polynomial;  // as given (empty when not)
  std::optional<Box> box;              // a polynomial's box
};

struct RunResult {
  ExtractionResult result;             // in world coordinates
  std::optional<SurfaceMesh> surface;  // when asked for, in world coordinates
  std::vector<std::string> notices;    // the source's notices, then the extraction's notes
  SourceInfo source;
  Box domain;                    // the field's domain, in field coordinates
  RigidMotion world_from_field;  // the source's own frame
  ExtractionOptions options;     // as used (flat_curvature resolved)
  // Reading the source and making its field (a mesh's fit is most of a mesh's time); the
  // extraction's own time is result.stats.seconds.
  double load_seconds = 0;
};

// Every setting of the request against run/settings.hpp's table, and the placement: throws
// ridges::Error naming what is out of range. run_extraction calls it first; the C ABI calls it
// when a job starts, so bad settings are refused before a thread exists.
void validate_run_request(const RunRequest& request);

// `base` with what the loaded source knows of itself: its noise model for the confidence stage
// (noise, feature scale, slope noise) and its suggested flatness.
ExtractionOptions options_for_source(ExtractionOptions base, const LoadedSource& source);

// Throws ridges::Error for bad input and ridges::Cancelled through `control`, whose progress
// runs over loading (0..0.1; 0..0.7 for meshes and point clouds, which are fitted while
// loading), extraction and the optional isosurface (the last 0.1).
RunResult run_extraction(const RunRequest& request, const RunControl& control = {});

}  // namespace ridges
