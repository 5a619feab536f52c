// What each kind of source assumes when the user does not say, in one place (DESIGN.md section 1):
// the interior side, the smoothing of distance fields and the flatness threshold. The isovalue's
// default is a rule per kind, applied by its reader: 0 for polynomials, B-spline models and level
// sets and meshes (open ones too: the winding number closes them); half the largest value for fog
// VDBs; mid-range for dense volumes; for open meshes wound both ways, an offset shell
// (mesh_source.hpp).
#pragma once

#include "ridges/surface/surface.hpp"

namespace ridges {

enum class SourceKind { Polynomial, BSplineModel, VdbLevelSet, VdbFog, Volume, Mesh, Points };

struct SourceDefaults {
  Interior interior = Interior::Below;
  // Gaussian passes on the distance field (meshes and point clouds; others have none).
  int smoothing = 0;
  // Suggested ExtractionOptions::flat_curvature (in 1 / diagonal): meshes and point clouds have
  // planar parts whose curvature directions are noise; analytic and volume sources get 0.
  double flat_curvature = 0;
};

constexpr SourceDefaults source_defaults(SourceKind kind) {
  switch (kind) {
    case SourceKind::Polynomial:
    case SourceKind::BSplineModel:
    case SourceKind::VdbLevelSet:
      return {Interior::Below, 0, 0.0};
    case SourceKind::VdbFog:
    case SourceKind::Volume:
      return {Interior::Above, 0, 0.0};
    case SourceKind::Mesh:
      return {Interior::Below, 1, 0.5};
    case SourceKind::Points:
      return {Interior::Below, 2, 0.5};
  }
  return {};
}

}  // namespace ridges
