#include "ridges/sources/mesh_source.hpp"

#include <assimp/postprocess.h>
#include <assimp/scene.h>
#include <openvdb/openvdb.h>
#include <openvdb/tools/Filter.h>
#include <openvdb/tools/LevelSetUtil.h>
#include <openvdb/tools/MeshToVolume.h>
#include <openvdb/tools/ParticlesToLevelSet.h>
#include <unistd.h>

#include <array>
#include <assimp/Importer.hpp>
#include <atomic>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <mutex>
#include <sstream>
#include <unordered_map>

#include "mesh_grids.hpp"
#include "ridges/error.hpp"
#include "ridges/extract/cancel.hpp"
#include "vdb_field.hpp"
#include "vdb_files.hpp"

namespace ridges {

namespace {

double physical_memory_bytes() {
  return static_cast<double>(sysconf(_SC_PHYS_PAGES)) * static_cast<double>(sysconf(_SC_PAGE_SIZE));
}

std::string gigabytes(double bytes) {
  std::ostringstream s;
  s.precision(3);
  s << bytes / (1024.0 * 1024 * 1024) << " GB";
  return s.str();
}

void check_resolution(int resolution) {
  if (resolution < 8 || resolution > 4096)
    throw Error("resolution " + std::to_string(resolution) + " is out of range 8..4096");
}

// Refuses up front a band that would not fit: ~48 bytes per narrow-band voxel (the float tree,
// the dilated candidate mask and the cell list), band voxels ~ area / h^2 * band width.
void check_memory(double area, double voxel, double band_voxels, const std::string& what) {
  const double voxels = area / (voxel * voxel) * band_voxels * 1.3;
  const double bytes = 48.0 * voxels;
  const double available = 0.8 * physical_memory_bytes();
  if (bytes > available)
    throw Error(what + ": at this resolution the distance field needs about " + gigabytes(bytes) +
                ", more than this machine has (" + gigabytes(available) +
                " usable); lower --resolution");
}

}  // namespace

TriangleMesh read_mesh_file(const std::string& path) {
  if (!std::filesystem::exists(path)) throw Error(path + ": no such file");
  Assimp::Importer importer;
  const aiScene* scene = importer.ReadFile(
      path, aiProcess_Triangulate | aiProcess_JoinIdenticalVertices | aiProcess_SortByPType);
  if (!scene) throw Error(path + ": cannot read mesh (" + importer.GetErrorString() + ")");
  // Readers split a vertex wherever its normal or texture coordinate differs (UV seams, hard
  // edges), and files may hold several meshes: vertices at the same position are welded, or a
  // closed surface would read as open and lose its inside.
  TriangleMesh mesh;
  std::map<std::array<float, 3>, std::int32_t> index_of;
  for (unsigned mi = 0; mi < scene->mNumMeshes; ++mi) {
    const aiMesh* m = scene->mMeshes[mi];
    std::vector<std::int32_t> welded(m->mNumVertices);
    for (unsigned v = 0; v < m->mNumVertices; ++v) {
      const std::array<float, 3> p{m->mVertices[v].x, m->mVertices[v].y, m->mVertices[v].z};
      const auto [it, added] = index_of.emplace(p, static_cast<std::int32_t>(mesh.xyz.size() / 3));
      if (added) mesh.xyz.insert(mesh.xyz.end(), p.begin(), p.end());
      welded[v] = it->second;
    }
    for (unsigned f = 0; f < m->mNumFaces; ++f) {
      const aiFace& face = m->mFaces[f];
      if (face.mNumIndices != 3) continue;  // points and lines
      for (int k = 0; k < 3; ++k) mesh.faces.push_back(welded[face.mIndices[k]]);
    }
  }
  return mesh;
}

std::vector<Vec3> read_point_file(const std::string& path) {
  if (!std::filesystem::exists(path)) throw Error(path + ": no such file");
  std::string ext = std::filesystem::path(path).extension().string();
  for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  std::vector<Vec3> points;
  if (ext == ".xyz" || ext == ".txt") {
    std::ifstream in(path);
    if (!in) throw Error(path + ": cannot open");
    std::string line;
    for (int number = 1; std::getline(in, line); ++number) {
      if (auto hash = line.find('#'); hash != std::string::npos) line.erase(hash);
      std::istringstream words(line);
      Vec3 p;
      if (!(words >> p.x)) continue;
      if (!(words >> p.y >> p.z) || !is_finite(p))
        throw Error(path + ":" + std::to_string(number) + ": expected 'x y z [nx ny nz]'");
      points.push_back(p);
    }
    return points;
  }
  const TriangleMesh m = read_mesh_file(path);
  for (std::size_t i = 0; i + 2 < m.xyz.size(); i += 3)
    points.push_back({m.xyz[i], m.xyz[i + 1], m.xyz[i + 2]});
  return points;
}

// Distance fields of triangles and sphere unions have creases at voxel scale (facet edges,
// sphere seams) that the B-spline keeps as curvature noise: hundreds of spurious ridges and
// umbilics. A few Gaussian passes of one voxel remove them; the surface moves by well under a
// voxel (measured on a meshed ellipsoid: ridges 5834 -> 88, umbilics within 0.006).
static int smoothing_passes(const SourceSpec& spec, int automatic) {
  if (spec.smoothing > 20) throw Error("smoothing must be at most 20 passes");
  return spec.smoothing < 0 ? automatic : spec.smoothing;
}

// OpenVDB's long operations ask an interrupter; this one answers from the user's cancel flag.
// An interrupted operation returns a partial grid; smooth_distance, which follows every
// conversion, checks the flag first.
class CancelInterrupter : public openvdb::util::NullInterrupter {
 public:
  explicit CancelInterrupter(const std::atomic<bool>* cancel) : cancel_(cancel) {}
  bool wasInterrupted(int = -1) override { return cancel_ && cancel_->load(); }

 private:
  const std::atomic<bool>* cancel_;
};

// Signed or unsigned distances alike. Checks the cancel flag first, since the conversion before
// it returns a partial grid when interrupted.
static void smooth_distance(openvdb::FloatGrid& grid, int passes, int width,
                            CancelInterrupter& stop, const std::atomic<bool>* cancel) {
  check_cancel(cancel);
  if (passes == 0) return;
  // A plain Gaussian (no renormalisation): near the surface the filtered distance stays a
  // distance to first order, and OpenVDB's level-set tracker would not stop when cancelled.
  openvdb::tools::Filter<openvdb::FloatGrid> filter(grid, &stop);
  for (int i = 0; i < passes; ++i) {
    filter.gaussian(width);
    check_cancel(cancel);
  }
}

MeshGrid mesh_level_set(const TriangleMesh& mesh, const SourceSpec& spec) {
  initialize_openvdb();
  check_resolution(spec.resolution);
  const std::size_t nv = mesh.xyz.size() / 3, nf = mesh.faces.size() / 3;
  if (mesh.xyz.size() % 3 || mesh.faces.size() % 3)
    throw Error("mesh arrays must hold 3 numbers per vertex and 3 indices per triangle");
  if (nv == 0 || nf == 0) throw Error("the mesh is empty (no vertices or no triangles)");
  std::vector<openvdb::Vec3s> points(nv);
  Vec3 lo{INFINITY, INFINITY, INFINITY}, hi{-INFINITY, -INFINITY, -INFINITY};
  for (std::size_t v = 0; v < nv; ++v) {
    const Vec3 p{mesh.xyz[3 * v], mesh.xyz[3 * v + 1], mesh.xyz[3 * v + 2]};
    if (!is_finite(p)) throw Error("mesh vertex " + std::to_string(v) + " is not finite");
    points[v] = openvdb::Vec3s(mesh.xyz[3 * v], mesh.xyz[3 * v + 1], mesh.xyz[3 * v + 2]);
    for (int a = 0; a < 3; ++a) {
      lo[a] = std::min(lo[a], p[a]);
      hi[a] = std::max(hi[a], p[a]);
    }
  }
  // Triangles: indices checked; degenerate ones (repeated vertex or zero area) dropped.
  std::vector<openvdb::Vec3I> triangles;
  triangles.reserve(nf);
  std::map<std::pair<std::int32_t, std::int32_t>, int> edges;
  double area = 0;
  std::size_t degenerate = 0;
  for (std::size_t f = 0; f < nf; ++f) {
    const std::int32_t* t = &mesh.faces[3 * f];
    for (int k = 0; k < 3; ++k)
      if (t[k] < 0 || static_cast<std::size_t>(t[k]) >= nv)
        throw Error("triangle " + std::to_string(f) + " refers to vertex " + std::to_string(t[k]) +
                    ", but the mesh has " + std::to_string(nv));
    const openvdb::Vec3s e1 = points[t[1]] - points[t[0]], e2 = points[t[2]] - points[t[0]];
    const double a = 0.5 * e1.cross(e2).length();
    if (t[0] == t[1] || t[1] == t[2] || t[0] == t[2] || !(a > 0)) {
      ++degenerate;
      continue;
    }
    area += a;
    triangles.emplace_back(t[0], t[1], t[2]);
    for (int k = 0; k < 3; ++k) {
      std::int32_t a0 = t[k], b0 = t[(k + 1) % 3];
      if (a0 > b0) std::swap(a0, b0);
      ++edges[{a0, b0}];
    }
  }
  if (triangles.empty()) throw Error("the mesh has only degenerate triangles");
  bool closed_manifold = true;
  for (const auto& [e, count] : edges) closed_manifold &= count == 2;

  const double longest = std::max({hi.x - lo.x, hi.y - lo.y, hi.z - lo.z});
  if (!(longest > 0)) throw Error("the mesh is flat in every direction");
  const double voxel = longest / spec.resolution;
  // Facets much larger than a voxel are geometry to the distance field: their creases would come
  // out as a grid of ridges. The smoothing then spans half the median edge (up to 4 voxels),
  // and the narrow band widens so the filter never reaches its edge.
  std::vector<double> lengths;
  lengths.reserve(edges.size());
  for (const auto& [e, count] : edges)
    lengths.push_back((points[e.first] - points[e.second]).length());
  std::nth_element(lengths.begin(), lengths.begin() + lengths.size() / 2, lengths.end());
  const double median_edge = lengths[lengths.size() / 2];
  const int width = std::clamp(static_cast<int>(std::lround(0.5 * median_edge / voxel)), 1, 4);
  const float half_width = static_cast<float>(spec.degree + 3 + 4 * (width - 1));
  check_memory(area, voxel, 2 * half_width, "mesh");

  MeshGrid out;
  CancelInterrupter stop(spec.cancel);
  const openvdb::math::Transform::Ptr xform =
      openvdb::math::Transform::createLinearTransform(voxel);
  if (closed_manifold || getenv("RIDGES_FORCE_SIGNED")) {
    out.grid = openvdb::tools::meshToLevelSet<openvdb::FloatGrid>(stop, *xform, points, triangles,
                                                                  half_width);
    out.iso = 0.0;
    const int passes = smoothing_passes(spec, 1);
    smooth_distance(*out.grid, passes, width, stop, spec.cancel);
    if (passes > 0 && width > 1)
      out.notices.push_back("the mesh's edges (median " + std::to_string(median_edge) +
                            ") are longer than a voxel (" + std::to_string(voxel) +
                            "): smoothed over " + std::to_string(width) + " voxels");
  } else {
    out.grid = openvdb::tools::meshToUnsignedDistanceField<openvdb::FloatGrid>(
        stop, *xform, points, triangles, std::vector<openvdb::Vec4I>(), 2 * half_width);
    // Smoothing raises the field's minimum along the mesh; the isovalue keeps clear of it.
    const int passes = smoothing_passes(spec, 1);
    smooth_distance(*out.grid, passes, 1, stop, spec.cancel);
    out.iso = voxel * (1 + passes);
    out.notices.push_back(
        "the mesh is open or not manifold: using the unsigned distance, isovalue " +
        std::to_string(out.iso) + ": ridges lie on a thin shell around it");
  }
  if (degenerate)
    out.notices.push_back(std::to_string(degenerate) + " degenerate triangles were ignored");
  return out;
}

// A level set from a mesh or points as a surface source (interior below, flat parts ignored).
static LoadedSource level_set_source(MeshGrid&& g, const SourceSpec& spec, const char* kind) {
  LoadedSource out = vdb_grid_source<openvdb::FloatGrid>(g.grid, spec.degree);
  out.surface.iso = spec.iso.value_or(g.iso);
  out.surface.interior = spec.interior.value_or(Interior::Below);
  out.kind = kind;
  out.flat_curvature = 0.5;
  out.notices = std::move(g.notices);
  return out;
}

LoadedSource mesh_to_surface(const TriangleMesh& mesh, const SourceSpec& spec) {
  return level_set_source(mesh_level_set(mesh, spec), spec, "mesh");
}

namespace {

struct ParticleList {
  using PosType = openvdb::Vec3R;
  std::vector<openvdb::Vec3R> p;
  double radius = 1;
  std::size_t size() const { return p.size(); }
  void getPos(std::size_t n, openvdb::Vec3R& xyz) const { xyz = p[n]; }
  void getPosRad(std::size_t n, openvdb::Vec3R& xyz, openvdb::Real& r) const {
    xyz = p[n];
    r = radius;
  }
};

// Mean distance to the nearest other point, over a sample, with a uniform hash grid.
double mean_spacing(const std::vector<Vec3>& pts, double cell) {
  std::unordered_multimap<std::int64_t, std::size_t> grid;
  auto key = [&](long x, long y, long z) {
    return (static_cast<std::int64_t>(x) * 73856093) ^ (static_cast<std::int64_t>(y) * 19349663) ^
           (static_cast<std::int64_t>(z) * 83492791);
  };
  auto cell_of = [&](Vec3 p, long c[3]) {
    for (int a = 0; a < 3; ++a) c[a] = static_cast<long>(std::floor(p[a] / cell));
  };
  for (std::size_t i = 0; i < pts.size(); ++i) {
    long c[3];
    cell_of(pts[i], c);
    grid.emplace(key(c[0], c[1], c[2]), i);
  }
  const std::size_t stride = std::max<std::size_t>(1, pts.size() / 2000);
  double sum = 0;
  int count = 0;
  for (std::size_t i = 0; i < pts.size(); i += stride) {
    long c[3];
    cell_of(pts[i], c);
    double best = INFINITY;
    for (long x = c[0] - 1; x <= c[0] + 1; ++x)
      for (long y = c[1] - 1; y <= c[1] + 1; ++y)
        for (long z = c[2] - 1; z <= c[2] + 1; ++z) {
          auto r = grid.equal_range(key(x, y, z));
          for (auto it = r.first; it != r.second; ++it)
            if (it->second != i) best = std::min(best, norm(pts[it->second] - pts[i]));
        }
    if (std::isfinite(best)) {
      sum += best;
      ++count;
    }
  }
  return count ? sum / count : cell;
}

}  // namespace

MeshGrid points_level_set(const std::vector<Vec3>& pts, const SourceSpec& spec) {
  initialize_openvdb();
  check_resolution(spec.resolution);
  if (pts.size() < 4) throw Error("the point cloud has fewer than 4 points");
  Vec3 lo{INFINITY, INFINITY, INFINITY}, hi{-INFINITY, -INFINITY, -INFINITY};
  for (std::size_t i = 0; i < pts.size(); ++i) {
    if (!is_finite(pts[i])) throw Error("point " + std::to_string(i) + " is not finite");
    for (int a = 0; a < 3; ++a) {
      lo[a] = std::min(lo[a], pts[i][a]);
      hi[a] = std::max(hi[a], pts[i][a]);
    }
  }
  const double longest = std::max({hi.x - lo.x, hi.y - lo.y, hi.z - lo.z});
  if (!(longest > 0)) throw Error("all points coincide");
  const double spacing = mean_spacing(pts, longest / std::cbrt(static_cast<double>(pts.size())));
  // Spheres of twice the point spacing close the gaps between samples; the voxel must be at
  // most radius / 1.5 or OpenVDB skips the particle.
  ParticleList list;
  list.radius = 2.0 * spacing;
  const double voxel = std::min(longest / spec.resolution, list.radius / 1.6);
  const float half_width = static_cast<float>(spec.degree + 3);
  const double shell_area = 2.0 * ((hi.x - lo.x) * (hi.y - lo.y) + (hi.y - lo.y) * (hi.z - lo.z) +
                                   (hi.z - lo.z) * (hi.x - lo.x));
  check_memory(shell_area, voxel, 2 * half_width, "point cloud");
  for (const Vec3& p : pts) list.p.emplace_back(p.x, p.y, p.z);
  openvdb::FloatGrid::Ptr grid = openvdb::createLevelSet<openvdb::FloatGrid>(voxel, half_width);
  CancelInterrupter stop(spec.cancel);
  openvdb::tools::ParticlesToLevelSet<openvdb::FloatGrid> raster(*grid, &stop);
  raster.rasterizeSpheres(list);
  raster.finalize(true);
  smooth_distance(*grid, smoothing_passes(spec, 2), 1, stop, spec.cancel);
  MeshGrid out;
  out.grid = grid;
  out.iso = 0.0;
  out.notices.push_back("point cloud: union of spheres of radius " + std::to_string(list.radius) +
                        " (twice the mean point spacing)");
  return out;
}

LoadedSource points_to_surface(const std::vector<Vec3>& pts, const SourceSpec& spec) {
  return level_set_source(points_level_set(pts, spec), spec, "points");
}

}  // namespace ridges
