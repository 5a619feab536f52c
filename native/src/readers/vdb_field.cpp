#include "vdb_field.hpp"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>

#include "memory_guard.hpp"
#include "ridges/error.hpp"
#include "ridges/field/dense_grid.hpp"
#include "ridges/readers/volume_noise.hpp"
#include "vdb_coefficients.hpp"

namespace ridges {

namespace {
constexpr int kMaxVdbIndex = 1 << 30;
constexpr int kMaxVdbSpan = 1 << 24;
// A grid whose padded active box has at most this many voxels (128 MB of doubles), or no more
// than kDenseRatio per active voxel, is copied into a dense array: evaluation then reads blocks
// in place and the surface cells are bounded from the array instead of gathering each
// candidate cell's block from the tree (the CT head as a VDB took 49.2 s against 29.5 s as
// NRRD, medians of 3).
constexpr double kDenseAlways = 1 << 24;
constexpr double kDenseRatio = 8;

// The box `offset` .. `offset + dim - 1` of the grid as dense coefficients, inactive voxels at
// their tile or background value (what VdbCoefficients::gather reads there); null when
// DenseCoefficients refuses one of those as not finite (only active values and the background
// are checked on reading).
template <typename GridT>
std::shared_ptr<const CoefficientSource> dense_coefficients(const GridT& grid,
                                                            openvdb::Coord offset, Index3 dim,
                                                            const Vec3& blur) {
  std::vector<double> values(static_cast<std::size_t>(dim[0]) * dim[1] * dim[2]);
  tbb::parallel_for(0, dim[2], [&](int k) {
    typename GridT::ConstAccessor acc = grid.getConstAccessor();
    std::size_t n = static_cast<std::size_t>(k) * dim[0] * dim[1];
    for (int j = 0; j < dim[1]; ++j)
      for (int i = 0; i < dim[0]; ++i)
        values[n++] = static_cast<double>(acc.getValue(offset + openvdb::Coord(i, j, k)));
  });
  if (blur.x > 0 || blur.y > 0 || blur.z > 0) {
    DenseGrid g;
    g.size = dim;
    g.values = std::move(values);
    blur_grid(g, blur);
    values = std::move(g.values);
  }
  try {
    return std::make_shared<DenseCoefficients>(dim, std::move(values));
  } catch (const Error&) {
    return nullptr;
  }
}
}  // namespace

template <typename GridT>
LoadedSource vdb_grid_source(typename GridT::ConstPtr grid, int degree, double feature_scale,
                             Vec3* applied_blur) {
  const openvdb::math::Transform& xform = grid->transform();
  if (!xform.isLinear()) throw Error("the VDB grid's transform is not linear; not supported");
  const openvdb::Mat4d m = xform.baseMap()->getAffineMap()->getMat4();
  // OpenVDB maps row vectors: world = ijk * m. As columns: world = A ijk + t.
  double A[3][3];
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) A[r][c] = m(c, r);
  LoadedSource out;
  Vec3 scale;
  split_rotation_scale(A, out.world_from_field.R, scale);
  out.world_from_field.t = {m(3, 0), m(3, 1), m(3, 2)};

  const openvdb::CoordBBox active = grid->evalActiveVoxelBoundingBox();
  if (active.empty()) throw Error("the VDB grid has no active voxels");
  // Refused up front: index arithmetic near 2^31 would overflow, a span of millions of voxels
  // means knot vectors of that length, and every active voxel may become a candidate cell.
  static const char* const axes[] = {"x", "y", "z"};
  for (int a = 0; a < 3; ++a) {
    if (active.min()[a] < -kMaxVdbIndex || active.max()[a] > kMaxVdbIndex)
      throw Error(
          "the VDB grid has active voxels at index " +
          std::to_string(active.min()[a] < -kMaxVdbIndex ? active.min()[a] : active.max()[a]) +
          " along " + axes[a] + ", beyond +-2^30: not supported");
    if (active.dim()[a] > kMaxVdbSpan)
      throw Error("the VDB grid's active voxels span " + std::to_string(active.dim()[a]) +
                  " voxels along " + axes[a] +
                  " (at most 2^24 are supported): are there stray "
                  "voxels far from the rest?");
  }
  check_memory(32.0 * static_cast<double>(grid->activeVoxelCount()), "the VDB grid",
               "it has " + std::to_string(grid->activeVoxelCount()) +
                   " active voxels (active tiles count in full); deactivate or prune them");
  // A feature scale's Gaussian (volume_noise.hpp), as for voxel volumes.
  const Vec3 blur = feature_scale > 0 ? scale_blur(scale, feature_scale, degree) : Vec3{0, 0, 0};
  const bool blurred = blur.x > 0 || blur.y > 0 || blur.z > 0;
  // Pad by the degree so the domain reaches past the active region into the background, and by
  // the blur's reach so that the background is smoothed into it as it is.
  const int pad = degree + 2 + static_cast<int>(std::ceil(3 * std::max({blur.x, blur.y, blur.z})));
  const openvdb::Coord offset = active.min() - openvdb::Coord(pad);
  const openvdb::Coord dim = active.dim() + openvdb::Coord(2 * pad);
  const Index3 size{dim.x(), dim.y(), dim.z()};
  const double box = static_cast<double>(size[0]) * size[1] * size[2];
  // The copy and the surface cells' straddle bits of it (a byte per voxel) beside the tree.
  const bool dense =
      (box <= kDenseAlways || box <= kDenseRatio * static_cast<double>(grid->activeVoxelCount())) &&
      fits_in_memory(9 * box + 32.0 * static_cast<double>(grid->activeVoxelCount()));
  std::shared_ptr<const CoefficientSource> coefficients;
  if (dense) coefficients = dense_coefficients(*grid, offset, size, blur);
  if (applied_blur) *applied_blur = coefficients ? blur : Vec3{0, 0, 0};
  if (!coefficients) {
    if (blurred)
      out.notices.push_back(
          "the VDB grid is too sparse to copy dense: --scale does not smooth it, it is used as "
          "given");
    coefficients = std::make_shared<VdbCoefficients<GridT>>(grid, offset, size);
  }
  const Vec3 origin{scale.x * offset.x(), scale.y * offset.y(), scale.z * offset.z()};
  out.surface.field =
      std::make_shared<BSplineField>(make_uniform_field(coefficients, scale, origin, degree));
  return out;
}

template LoadedSource vdb_grid_source<openvdb::FloatGrid>(openvdb::FloatGrid::ConstPtr, int, double,
                                                          Vec3*);
template LoadedSource vdb_grid_source<openvdb::DoubleGrid>(openvdb::DoubleGrid::ConstPtr, int,
                                                           double, Vec3*);

}  // namespace ridges
