#include "ridges/readers/vdb_source.hpp"

#include <openvdb/openvdb.h>

#include <cmath>
#include <filesystem>
#include <mutex>

#include "memory_guard.hpp"
#include "ridges/error.hpp"
#include "ridges/readers/source_defaults.hpp"
#include "ridges/readers/volume_noise.hpp"
#include "vdb_field.hpp"
#include "vdb_files.hpp"

namespace ridges {

namespace {

std::string class_name(openvdb::GridClass c) {
  switch (c) {
    case openvdb::GRID_LEVEL_SET:
      return "level set";
    case openvdb::GRID_FOG_VOLUME:
      return "fog volume";
    case openvdb::GRID_STAGGERED:
      return "staggered";
    default:
      return "unknown";
  }
}

bool is_scalar_type(const std::string& t) {
  return t == "float" || t == "double" || t == "int32" || t == "int64" || t == "half";
}

template <typename SrcGrid>
openvdb::DoubleGrid::Ptr to_double(const SrcGrid& src) {
  auto out = openvdb::DoubleGrid::create(static_cast<double>(src.background()));
  out->setTransform(src.transform().copy());
  out->setGridClass(src.getGridClass());
  auto acc = out->getAccessor();
  for (auto it = src.cbeginValueOn(); it; ++it) {
    if (it.isVoxelValue()) {
      acc.setValue(it.getCoord(), static_cast<double>(*it));
    } else {
      openvdb::CoordBBox box;
      it.getBoundingBox(box);
      out->fill(box, static_cast<double>(*it), true);
    }
  }
  return out;
}

}  // namespace

std::vector<VdbGridInfo> list_vdb_grids(const std::string& path) {
  initialize_openvdb();
  if (!std::filesystem::exists(path)) throw Error(path + ": no such file");
  check_vdb_structure(path);
  std::vector<VdbGridInfo> out;
  try {
    openvdb::io::File file(path);
    file.open(false);
    openvdb::GridPtrVecPtr grids = file.readAllGridMetadata();
    for (const openvdb::GridBase::Ptr& g : *grids)
      out.push_back({g->getName(), g->valueType(), class_name(g->getGridClass())});
    file.close();
  } catch (const openvdb::Exception& e) {
    throw Error(path + ": not a readable VDB file (" + e.what() + ")");
  }
  return out;
}

namespace {

// At most this many voxels are copied to measure a fog volume's noise (8 bytes each).
constexpr double kMaxNoiseVoxels = 1 << 25;

// A fog volume's noise (volume_noise.hpp), measured on a dense copy of its active box laid out
// in the field's coordinates (voxel ijk at scale * ijk, as vdb_grid_source puts it).
template <typename GridT>
void weigh_vdb_noise(const GridT& grid, LoadedSource& out, int degree, const Vec3& blur) {
  const openvdb::CoordBBox box = grid.evalActiveVoxelBoundingBox();
  const double count = static_cast<double>(box.dim().x()) * box.dim().y() * box.dim().z();
  if (box.empty() || count > kMaxNoiseVoxels || !fits_in_memory(8 * count)) {
    out.notices.push_back("the volume is too large to measure its noise: confidence is 1");
    return;
  }
  const openvdb::Vec3d voxel = grid.voxelSize();
  DenseGrid dense;
  dense.size = {box.dim().x(), box.dim().y(), box.dim().z()};
  dense.spacing = {voxel.x(), voxel.y(), voxel.z()};
  dense.origin = {voxel.x() * box.min().x(), voxel.y() * box.min().y(), voxel.z() * box.min().z()};
  dense.values.resize(static_cast<std::size_t>(count));
  typename GridT::ConstAccessor acc = grid.getConstAccessor();
  std::size_t n = 0;
  for (int k = box.min().z(); k <= box.max().z(); ++k)
    for (int j = box.min().y(); j <= box.max().y(); ++j)
      for (int i = box.min().x(); i <= box.max().x(); ++i)
        dense.values[n++] = acc.getValue(openvdb::Coord(i, j, k));
  weigh_by_noise(out, volume_noise(dense, *out.surface.field, out.surface.iso, degree, blur));
}

}  // namespace

LoadedSource load_vdb(const std::string& path, const SourceSpec& spec) {
  const MemoryBudget budget(spec.max_memory);  // as mesh_to_surface: callers may not set it
  const std::vector<VdbGridInfo> grids = list_vdb_grids(path);
  auto describe = [&] {
    std::string s;
    for (const VdbGridInfo& g : grids)
      s += (s.empty() ? "" : ", ") + g.name + " (" + g.type + ", " + g.grid_class + ")";
    return s.empty() ? std::string("none") : s;
  };
  const VdbGridInfo* chosen = nullptr;
  for (const VdbGridInfo& g : grids)
    if (spec.grid.empty() ? is_scalar_type(g.type) : g.name == spec.grid) {
      chosen = &g;
      break;
    }
  if (!chosen)
    throw Error(
        path + ": " +
        (spec.grid.empty() ? std::string("no scalar grid") : "no grid named '" + spec.grid + "'") +
        "; the file has: " + describe());
  if (!is_scalar_type(chosen->type))
    throw Error(path + ": grid '" + chosen->name + "' holds " + chosen->type +
                " values; only scalar grids (float, double, int32, int64) describe a surface");

  openvdb::GridBase::Ptr base;
  try {
    openvdb::io::File file(path);
    file.open(false);
    base = file.readGrid(chosen->name);
    file.close();
  } catch (const openvdb::Exception& e) {
    throw Error(path + ": cannot read grid '" + chosen->name + "' (" + e.what() + ")");
  }
  LoadedSource out;
  Vec3 blur{0, 0, 0};                  // what --scale smoothed the values by (vdb_grid_source)
  openvdb::DoubleGrid::Ptr converted;  // an integer grid's values as doubles
  const bool level_set = base->getGridClass() == openvdb::GRID_LEVEL_SET;
  double max_value = 0;
  bool any = false;
  // Every active value must be finite (one inf voxel otherwise silently gives no ridges).
  auto note_max = [&](double v) {
    if (!std::isfinite(v))
      throw Error(path + ": grid '" + chosen->name + "' has a " +
                  (std::isnan(v) ? "NaN" : "infinite") +
                  " value among its active voxels; every value must be a finite number");
    max_value = any ? std::max(max_value, v) : v;
    any = true;
  };
  if (auto f = openvdb::gridPtrCast<openvdb::FloatGrid>(base)) {
    for (auto it = f->cbeginValueOn(); it; ++it) note_max(*it);
    if (!std::isfinite(f->background()))
      throw Error(path + ": grid '" + chosen->name + "' has a background that is not finite");
    out = vdb_grid_source<openvdb::FloatGrid>(f, spec.degree, spec.scale, &blur);
  } else if (auto d = openvdb::gridPtrCast<openvdb::DoubleGrid>(base)) {
    for (auto it = d->cbeginValueOn(); it; ++it) note_max(*it);
    if (!std::isfinite(d->background()))
      throw Error(path + ": grid '" + chosen->name + "' has a background that is not finite");
    out = vdb_grid_source<openvdb::DoubleGrid>(d, spec.degree, spec.scale, &blur);
  } else {
    if (auto i = openvdb::gridPtrCast<openvdb::Int32Grid>(base))
      converted = to_double(*i);
    else if (auto l = openvdb::gridPtrCast<openvdb::Int64Grid>(base))
      converted = to_double(*l);
    else
      throw Error(path + ": grid '" + chosen->name + "' of type " + chosen->type +
                  " is not supported");
    for (auto it = converted->cbeginValueOn(); it; ++it) note_max(*it);
    out = vdb_grid_source<openvdb::DoubleGrid>(converted, spec.degree, spec.scale, &blur);
  }
  out.kind = "vdb";
  if (level_set) {
    out.surface.interior =
        spec.interior.value_or(source_defaults(SourceKind::VdbLevelSet).interior);
    out.surface.iso = spec.iso.value_or(0.0);
  } else {
    out.surface.interior = spec.interior.value_or(source_defaults(SourceKind::VdbFog).interior);
    out.surface.iso = spec.iso.value_or(0.5 * max_value);
    if (!spec.iso)
      out.notices.push_back("grid '" + chosen->name + "' is not a level set: isovalue " +
                            std::to_string(out.surface.iso) +
                            " (half its largest value) used; set it with --iso");
    // A fog volume is data (a scan, a simulation): its noise weighs its ridges.
    if (auto f = openvdb::gridPtrCast<openvdb::FloatGrid>(base))
      weigh_vdb_noise(*f, out, spec.degree, blur);
    else if (auto d = openvdb::gridPtrCast<openvdb::DoubleGrid>(base))
      weigh_vdb_noise(*d, out, spec.degree, blur);
    else if (converted)  // integer grids (a CT's Hounsfield units) are data too
      weigh_vdb_noise(*converted, out, spec.degree, blur);
  }
  return out;
}

}  // namespace ridges
