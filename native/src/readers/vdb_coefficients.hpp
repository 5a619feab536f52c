// Coefficients that stay in an OpenVDB tree. Internal to the I/O layer: only files of
// native/src/sources/io include OpenVDB.
#pragma once

#include <openvdb/openvdb.h>
#include <openvdb/tools/Morphology.h>

#include <algorithm>

#include "ridges/field/coefficient_source.hpp"

namespace ridges {

template <typename GridT>
class VdbCoefficients final : public CoefficientSource {
 public:
  using TreeT = typename GridT::TreeType;
  using LeafT = typename TreeT::LeafNodeType;

  // Coefficient (0, 0, 0) is voxel `offset`; `size` coefficients per axis.
  VdbCoefficients(typename GridT::ConstPtr grid, openvdb::Coord offset, Index3 size)
      : grid_(std::move(grid)), offset_(offset), size_(size) {}

  Index3 size() const override { return size_; }

  // Copies whole 8^3 leaves where they exist; elsewhere a tile or the background is constant
  // over the leaf-sized brick, so one lookup fills it.
  void gather(Index3 first, Index3 count, double* out) const override {
    openvdb::tree::ValueAccessor<const TreeT, false> acc(grid_->tree());
    const int lo[3] = {first[0] + offset_.x(), first[1] + offset_.y(), first[2] + offset_.z()};
    const int hi[3] = {lo[0] + count[0] - 1, lo[1] + count[1] - 1, lo[2] + count[2] - 1};
    for (int bz = lo[2] & ~7; bz <= hi[2]; bz += 8)
      for (int by = lo[1] & ~7; by <= hi[1]; by += 8)
        for (int bx = lo[0] & ~7; bx <= hi[0]; bx += 8) {
          const openvdb::Coord origin(bx, by, bz);
          const LeafT* leaf = acc.probeConstLeaf(origin);
          const int z0 = std::max(lo[2], bz), z1 = std::min(hi[2], bz + 7);
          const int y0 = std::max(lo[1], by), y1 = std::min(hi[1], by + 7);
          const int x0 = std::max(lo[0], bx), x1 = std::min(hi[0], bx + 7);
          const double constant = leaf ? 0.0 : static_cast<double>(acc.getValue(origin));
          for (int z = z0; z <= z1; ++z)
            for (int y = y0; y <= y1; ++y) {
              double* row = out + (x0 - lo[0]) +
                            count[0] * (static_cast<std::size_t>(y - lo[1]) +
                                        count[1] * static_cast<std::size_t>(z - lo[2]));
              if (!leaf) {
                std::fill(row, row + (x1 - x0 + 1), constant);
                continue;
              }
              const auto* data = leaf->buffer().data();
              for (int x = x0; x <= x1; ++x)
                *row++ = static_cast<double>(data[LeafT::coordToOffset(openvdb::Coord(x, y, z))]);
            }
        }
  }

  // Cells near active voxels: the active topology dilated by the degree.
  std::optional<std::vector<Index3>> candidate_cells(Index3 degree) const override {
    openvdb::MaskGrid mask(false);
    mask.topologyUnion(*grid_);
    mask.tree().voxelizeActiveTiles();
    const int p = std::max({degree[0], degree[1], degree[2]});
    openvdb::tools::dilateActiveValues(mask.tree(), p, openvdb::tools::NN_FACE_EDGE_VERTEX,
                                       openvdb::tools::EXPAND_TILES);
    std::vector<Index3> cells;
    cells.reserve(mask.tree().activeVoxelCount());
    for (auto it = mask.tree().cbeginValueOn(); it; ++it) {
      const openvdb::Coord c = it.getCoord() - offset_;
      cells.push_back({c.x(), c.y(), c.z()});
    }
    std::sort(cells.begin(), cells.end(), [](const Index3& a, const Index3& b) {
      return std::tie(a[2], a[1], a[0]) < std::tie(b[2], b[1], b[0]);
    });
    return cells;
  }

 private:
  typename GridT::ConstPtr grid_;
  openvdb::Coord offset_;
  Index3 size_;
};

}  // namespace ridges
