// Where the input lies, for fields fitted to it (meshes, point clouds). A fit can close a sheet
// of its own where the input has none: Blender's default cylinder gets a thin ring past each
// cap's rim, 0.36 to 0.44 of the feature scale off the mesh, with rings of max ridges and short
// min ridges on it. Ridge points and umbilics farther than `radius` from the input have
// confidence 0 (confidence.hpp), so seeds there start no ridge by default and what lies there
// is hidden; the surface itself is left as fitted. So have those within the radius of the input's
// boundary (edges of one triangle): past a sheet's boundary, or a hole's, the field is the fit's
// own, and near it the fit is held on one side only (a cap of an ellipsoid had spurious ridges
// up to 0.2 feature scales inside its rim and as far past it).
#pragma once

#include <array>
#include <cstdint>
#include <unordered_map>
#include <vector>

#include "ridges/point_grid.hpp"
#include "ridges/vec3.hpp"

namespace ridges {

// At most about this many hash cells for a mesh (about 100 bytes each): cells grow beyond it.
inline constexpr double kMaxInputCells = 1 << 20;

class InputProximity {
 public:
  // Triangles index `vertices`; a cloud passes no triangles and its points are the input.
  // Degenerate triangles count by their edges.
  InputProximity(std::vector<Vec3> vertices,
                 const std::vector<std::array<std::int32_t, 3>>& triangles, double radius);

  // True when some triangle (or point) of the input lies within the radius of p.
  bool near(Vec3 p) const;
  // True when some boundary edge (of one triangle only) lies within the radius of p.
  bool near_boundary(Vec3 p) const;
  std::size_t boundary_edges() const { return edges_.size(); }
  double radius() const { return radius_; }

 private:
  // Triangles are cut into pieces with edges at most a spacing long and filed under the hash
  // cells of the pieces' corners: every point of a piece is within spacing / sqrt 3 of a corner.
  // Cells are that much wider than the radius (spacing = radius / 2 unless kMaxInputCells widens
  // them), so a triangle within the radius of p is filed in p's cell or in one of the 26 around
  // it.
  std::vector<Vec3> vertices_;
  std::vector<std::array<std::int32_t, 3>> triangles_;
  std::unordered_map<std::int64_t, std::vector<std::int32_t>> cells_;
  std::vector<std::array<std::int32_t, 2>> edges_;  // the boundary, filed as the triangles
  std::unordered_map<std::int64_t, std::vector<std::int32_t>> edge_cells_;
  PointGrid points_;  // a cloud's points
  double radius_, cell_ = 0;
};

// Drops the connected pieces of a triangle mesh (the isosurface's, --surface-mesh) with no vertex
// near the input, and the vertices only they used; returns how many triangles went.
long long drop_pieces_off_input(std::vector<Vec3>& vertices,
                                std::vector<std::array<int, 3>>& triangles,
                                const InputProximity& input);

// Squared distance from p to the triangle (a, b, c); a degenerate one's is to its edges.
double squared_distance_to_triangle(Vec3 p, Vec3 a, Vec3 b, Vec3 c);

}  // namespace ridges
