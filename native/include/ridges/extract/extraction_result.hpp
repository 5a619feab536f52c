// What an extraction produces: ridges with per-point values, umbilics and statistics. This is the
// content of the JSON result (../shared/DESIGN.md section 6) as C++ values. (The ridge *types* of
// DESIGN section 2, crest / elliptic / hyperbolic, are PointClass.)
#pragma once

#include <map>
#include <string>
#include <vector>

#include "ridges/extract/surface_cells.hpp"
#include "ridges/vec3.hpp"

namespace ridges {

enum class Curvature { Max, Min };  // ridge of k1 (phi1 = 0) or of k2 (phi2 = 0)
enum class PointClass { Crest, Elliptic, Hyperbolic };
enum class EndReason { Closed, Umbilic, Boundary, Junction, Degenerate, Limit };
enum class UmbilicKind { Lemon, Star, Monstar, Degenerate };

const char* to_string(Curvature c);
const char* to_string(PointClass c);
const char* to_string(EndReason r);
const char* to_string(UmbilicKind k);

struct Ridge {
  Curvature curvature = Curvature::Max;
  bool closed = false;  // a closed ridge repeats its first point at the end
  std::vector<Vec3> points;
  std::vector<PointClass> point_class;
  std::vector<double> k1, k2;
  std::vector<double> residual;   // |phi| / |grad_S phi| / domain diagonal
  std::vector<double> P;          // P1 (max ridges) or P2 (min ridges): decides the class
  std::vector<double> phi_slope;  // |grad_S phi|: how sharply phi crosses zero (0 at umbilics)
  std::vector<double> point_confidence;  // 0..1 (confidence.hpp)
  EndReason ends[2] = {EndReason::Limit, EndReason::Limit};
  double length = 0, strength = 0, sharpness = 0;
  double confidence = 1;  // length-weighted mean of the points'
};

struct Umbilic {
  Vec3 position;
  double index = 0;  // +0.5, -0.5, or 0 when degenerate
  UmbilicKind kind = UmbilicKind::Degenerate;
  int ridges = 0;    // 1 or 3 from the cubic's discriminant; 0 when degenerate
  double k = 0;      // the common curvature k1 = k2
  double cubic = 0;  // |(b0, b1, b2, b3)| there: how fast k1 - k2 grows around it
  // How alike it grows in every direction: the smallest over the largest singular value of the
  // map from the tangent plane to the traceless curvature (umbilic_geometry.hpp); 1 for a
  // conformal one, 0 on a line of umbilics (the foot of a rounded rim of a surface of revolution).
  double isolation = 1;
  double confidence = 1;
};

struct ExtractionStats {
  double seconds = 0;
  std::vector<std::pair<std::string, double>> stages;  // in pipeline order
  int threads = 1;
  long long cells_total = 0, cells_retained = 0;  // knot-span cells, and those holding the surface
  long long seed_cells = 0;                       // sub-cells sampled for seeds
  std::map<std::string, long long> seeds;         // by kind: crossing, extremum, umbilic-ray
  long long seeds_dropped = 0;                    // seeds on an already traced ridge
  long long zero_gradient_samples = 0;            // surface samples with no tangent plane
  long long umbilic_like_samples = 0;             // samples where k1 = k2 (or flat)
  long long surface_samples = 0;
  long long ridges_below_confidence = 0;  // dropped by ExtractionOptions::min_confidence
  long long umbilics_below_confidence = 0;
  long long seeds_below_confidence = 0;  // started no ridge: below half of min_confidence
  // Traced ridges with points, and umbilics, farther from the input than
  // ExtractionOptions::input allows (confidence 0 there).
  long long ridges_off_input = 0, umbilics_off_input = 0;
  bool non_generic = false;  // umbilic or ridge-everywhere regions dominate (spheres, tori)
  std::vector<std::string> notes;
};

struct ExtractionResult {
  std::vector<Ridge> ridges;
  std::vector<Umbilic> umbilics;
  ExtractionStats stats;
  SurfaceCells cells;  // the knot-span cells that hold the surface (reused to mesh it)
  Box surface_extent;  // a box around the surface (surface_extent.hpp), in field coordinates
};

}  // namespace ridges
