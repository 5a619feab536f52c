// Data coming in: OpenVDB level sets and their transforms, meshes, NRRD volumes, the shared real
// data (skipped when ../shared/data is missing), and bad input.
#include <gtest/gtest.h>

#include <openvdb/openvdb.h>
#include <openvdb/tools/SignedFloodFill.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <random>

#include "ridges/error.hpp"
#include "ridges/extract/extract_ridges.hpp"
#include "ridges/readers/convert.hpp"
#include "ridges/readers/load_source.hpp"
#include "ridges/readers/mesh_source.hpp"
#include "ridges/readers/vdb_source.hpp"
#include "ridges/readers/volume_files.hpp"
#include "ridges/run/extraction_run.hpp"
#include "ridges/run/placement.hpp"
#include "support/shared_data.hpp"
#include "support/temp_dir.hpp"

namespace ridges {
namespace {

namespace fs = std::filesystem;

const double kA = 3, kB = 2, kC = 1;  // the ellipsoid of DESIGN.md section 4
const double kUx = kA * std::sqrt((kA * kA - kB * kB) / (kA * kA - kC * kC));
const double kUz = kC * std::sqrt((kB * kB - kC * kC) / (kA * kA - kC * kC));

using test::shared_data;
using test::TempDir;

// A narrow-band level set of the ellipsoid, f / |grad f| with f = x^2/a^2 + y^2/b^2 + z^2/c^2 - 1
// (zero exactly on the ellipsoid), in index space of voxel size h.
openvdb::FloatGrid::Ptr ellipsoid_level_set(double h) {
  openvdb::initialize();
  const float band = static_cast<float>(9 * h);
  auto grid = openvdb::FloatGrid::create(band);
  grid->setGridClass(openvdb::GRID_LEVEL_SET);
  grid->setName("surface");
  auto acc = grid->getAccessor();
  const int n[3] = {static_cast<int>((kA + 1) / h), static_cast<int>((kB + 1) / h),
                    static_cast<int>((kC + 1) / h)};
  for (int i = -n[0]; i <= n[0]; ++i)
    for (int j = -n[1]; j <= n[1]; ++j)
      for (int k = -n[2]; k <= n[2]; ++k) {
        const double x = i * h, y = j * h, z = k * h;
        const double f = x * x / (kA * kA) + y * y / (kB * kB) + z * z / (kC * kC) - 1;
        const double gx = 2 * x / (kA * kA), gy = 2 * y / (kB * kB), gz = 2 * z / (kC * kC);
        const double d = f / std::sqrt(gx * gx + gy * gy + gz * gz + 1e-300);
        if (std::abs(d) < band) acc.setValue(openvdb::Coord(i, j, k), static_cast<float>(d));
      }
  openvdb::tools::signedFloodFill(grid->tree());
  grid->setTransform(openvdb::math::Transform::createLinearTransform(h));
  return grid;
}

void write_grid(openvdb::GridBase::Ptr grid, const std::string& path) {
  openvdb::io::File file(path);
  file.write({grid});
  file.close();
}

void expect_ellipsoid_umbilics(const ExtractionResult& r, double tolerance) {
  ASSERT_EQ(r.umbilics.size(), 4u);
  for (const Umbilic& u : r.umbilics) {
    EXPECT_NEAR(std::abs(u.position.x), kUx, tolerance);
    EXPECT_NEAR(u.position.y, 0, tolerance);
    EXPECT_NEAR(std::abs(u.position.z), kUz, tolerance);
  }
}

TEST(VdbSource, LevelSetEllipsoidGivesTheUmbilicsAndPrincipalPlanes) {
  TempDir tmp;
  write_grid(ellipsoid_level_set(0.08), tmp.file("ellipsoid.vdb"));
  SourceSpec spec;
  spec.path = tmp.file("ellipsoid.vdb");
  const LoadedSource src = load_source(spec);
  EXPECT_EQ(src.kind, "vdb");
  EXPECT_EQ(src.surface.interior, Interior::Below);
  EXPECT_EQ(src.surface.iso, 0.0);
  ExtractionResult r = extract_ridges(src.surface);
  to_world(r, nullptr, src.world_from_field, std::nullopt);
  // Voxel-induced accuracy: the B-spline filters the sampled distance (voxel 0.08).
  expect_ellipsoid_umbilics(r, 0.02);
  EXPECT_LT(r.stats.cells_retained, r.stats.cells_total / 4);
  for (const Ridge& ridge : r.ridges) {
    double off = INFINITY;
    for (int axis = 0; axis < 3; ++axis) {
      double worst = 0;
      for (const Vec3& p : ridge.points) worst = std::max(worst, std::abs(p[axis]));
      off = std::min(off, worst);
    }
    EXPECT_LT(off, 0.01) << "a ridge off the principal planes";
  }
}

TEST(VdbSource, SparseGridsGiveTheFieldOfTheirDenseCopy) {
  // Grids whose active box is small or well filled are copied into a dense array; others stay
  // in the tree (a stray voxel far off makes the box 3,000 x 3,000 voxels wide). Both must be
  // the same field where they overlap, with the same ridges.
  TempDir tmp;
  const openvdb::FloatGrid::Ptr grid = ellipsoid_level_set(0.1);
  write_grid(grid, tmp.file("dense.vdb"));
  openvdb::FloatGrid::Ptr stray = grid->deepCopy();
  stray->tree().setValue(openvdb::Coord(3000, 3000, 0), 0.9f);  // outside: no surface there
  write_grid(stray, tmp.file("sparse.vdb"));
  SourceSpec a, b;
  a.path = tmp.file("dense.vdb");
  b.path = tmp.file("sparse.vdb");
  const LoadedSource dense = load_source(a), sparse = load_source(b);
  ASSERT_NE(dense.surface.field->coefficients().dense_values(), nullptr);
  ASSERT_EQ(sparse.surface.field->coefficients().dense_values(), nullptr);
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int trial = 0; trial < 200; ++trial) {
    const Vec3 p{kA * u(rng), kB * u(rng), kC * u(rng)};
    const FieldJet x = dense.surface.field->evaluate(p), y = sparse.surface.field->evaluate(p);
    for (int i = 0; i < kJetSize; ++i) ASSERT_NEAR(x.d[i], y.d[i], 1e-9 * (1 + std::abs(x.d[i])));
  }
  const ExtractionResult rd = extract_ridges(dense.surface), rs = extract_ridges(sparse.surface);
  EXPECT_EQ(rd.ridges.size(), rs.ridges.size());
  expect_ellipsoid_umbilics(rs, 0.02);
}

TEST(VdbSource, NonFiniteInactiveValuesKeepTheTree) {
  // Only active values and the background are checked on reading; an inactive NaN inside the
  // box must not stop the grid from loading (its dense copy is refused, the tree serves).
  TempDir tmp;
  openvdb::FloatGrid::Ptr grid = ellipsoid_level_set(0.1);
  grid->tree().setValueOff(openvdb::Coord(0, 0, 0), std::numeric_limits<float>::quiet_NaN());
  write_grid(grid, tmp.file("nan.vdb"));
  SourceSpec spec;
  spec.path = tmp.file("nan.vdb");
  const LoadedSource src = load_source(spec);
  EXPECT_EQ(src.surface.field->coefficients().dense_values(), nullptr);
  expect_ellipsoid_umbilics(extract_ridges(src.surface), 0.02);
}

TEST(VdbSource, GridTransformsMoveTheRidgesExactly) {
  TempDir tmp;
  const openvdb::FloatGrid::Ptr base = ellipsoid_level_set(0.1);
  write_grid(base, tmp.file("base.vdb"));
  // world = R (s x) + t with a rotation about a skew axis, scale 2, a translation.
  const double s = 2.0, angle = 0.7;
  const Vec3 axis = normalized(Vec3{1, 2, 3}), t{1.5, -2.0, 0.25};
  RigidMotion motion;
  const double c = std::cos(angle), si = std::sin(angle);
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) {
      const double cross_term =
          (i == j) ? 0.0 : ((3 + j - i) % 3 == 1 ? -1.0 : 1.0) * axis[3 - i - j];
      motion.R[i][j] = (i == j ? c : 0.0) + (1 - c) * axis[i] * axis[j] + si * cross_term;
    }
  motion.t = t;
  openvdb::Mat4d m = openvdb::Mat4d::identity();
  for (int r = 0; r < 3; ++r) {
    for (int col = 0; col < 3; ++col) m(col, r) = motion.R[r][col] * s * 0.1;
    m(3, r) = t[r];
  }
  openvdb::FloatGrid::Ptr moved = base->deepCopy();
  moved->setTransform(openvdb::math::Transform::createLinearTransform(m));
  write_grid(moved, tmp.file("moved.vdb"));

  auto run = [](const std::string& path) {
    SourceSpec spec;
    spec.path = path;
    const LoadedSource src = load_source(spec);
    ExtractionResult r = extract_ridges(src.surface);
    to_world(r, nullptr, src.world_from_field, std::nullopt);
    return r;
  };
  const ExtractionResult a = run(tmp.file("base.vdb")), b = run(tmp.file("moved.vdb"));
  ASSERT_EQ(a.umbilics.size(), b.umbilics.size());
  for (const Umbilic& ua : a.umbilics) {
    const Vec3 expected = motion.apply(s * ua.position);
    double best = INFINITY;
    for (const Umbilic& ub : b.umbilics) best = std::min(best, norm(ub.position - expected));
    EXPECT_LT(best, 1e-7);
  }
  // Every moved ridge point lies on the moved image of a ridge of the same curvature; curvatures
  // scale by 1/s.
  for (const Ridge& rb : b.ridges)
    for (std::size_t i = 0; i < rb.points.size(); i += 9) {
      double best = INFINITY;
      double k1 = 0;
      for (const Ridge& ra : a.ridges) {
        if (ra.curvature != rb.curvature) continue;
        for (std::size_t j = 0; j + 1 < ra.points.size(); ++j) {
          const Vec3 p = motion.apply(s * ra.points[j]), q = motion.apply(s * ra.points[j + 1]);
          const Vec3 pq = q - p;
          const double tt =
              std::clamp(dot(rb.points[i] - p, pq) / std::max(dot(pq, pq), 1e-300), 0.0, 1.0);
          const double d = norm(rb.points[i] - (p + tt * pq));
          if (d < best) {
            best = d;
            k1 = ra.k1[j] + tt * (ra.k1[j + 1] - ra.k1[j]);
          }
        }
      }
      EXPECT_LT(best, 1e-6);
      EXPECT_NEAR(rb.k1[i], k1 / s, 1e-3 * std::abs(k1 / s));
    }
}

// An icosphere subdivided `levels` times and stretched onto the ellipsoid: closed and manifold.
TriangleMesh ellipsoid_mesh(int levels) {
  const double g = (1 + std::sqrt(5.0)) / 2;
  std::vector<Vec3> v = {{-1, g, 0},  {1, g, 0},  {-1, -g, 0}, {1, -g, 0}, {0, -1, g},  {0, 1, g},
                         {0, -1, -g}, {0, 1, -g}, {g, 0, -1},  {g, 0, 1},  {-g, 0, -1}, {-g, 0, 1}};
  std::vector<std::array<int, 3>> f = {{0, 11, 5}, {0, 5, 1},  {0, 1, 7},   {0, 7, 10}, {0, 10, 11},
                                       {1, 5, 9},  {5, 11, 4}, {11, 10, 2}, {10, 7, 6}, {7, 1, 8},
                                       {3, 9, 4},  {3, 4, 2},  {3, 2, 6},   {3, 6, 8},  {3, 8, 9},
                                       {4, 9, 5},  {2, 4, 11}, {6, 2, 10},  {8, 6, 7},  {9, 8, 1}};
  for (int l = 0; l < levels; ++l) {
    std::map<std::pair<int, int>, int> mid;
    auto midpoint = [&](int a, int b) {
      const auto key = std::minmax(a, b);
      auto it = mid.find(key);
      if (it != mid.end()) return it->second;
      v.push_back(normalized(v[a] + v[b]));
      return mid[key] = static_cast<int>(v.size()) - 1;
    };
    std::vector<std::array<int, 3>> next;
    for (const auto& t : f) {
      const int ab = midpoint(t[0], t[1]), bc = midpoint(t[1], t[2]), ca = midpoint(t[2], t[0]);
      next.push_back({t[0], ab, ca});
      next.push_back({t[1], bc, ab});
      next.push_back({t[2], ca, bc});
      next.push_back({ab, bc, ca});
    }
    f = std::move(next);
  }
  TriangleMesh mesh;
  for (Vec3 p : v) {
    p = normalized(p);
    mesh.xyz.push_back(static_cast<float>(kA * p.x));
    mesh.xyz.push_back(static_cast<float>(kB * p.y));
    mesh.xyz.push_back(static_cast<float>(kC * p.z));
  }
  for (const auto& t : f)
    for (int k : t) mesh.faces.push_back(k);
  return mesh;
}

TEST(MeshSource, FinelyMeshedEllipsoidGivesFourUmbilicsNearTheClosedForm) {
  TempDir tmp;
  const TriangleMesh mesh = ellipsoid_mesh(5);  // 20480 triangles
  {
    std::ofstream off(tmp.file("ellipsoid.off"));
    off << "OFF\n" << mesh.xyz.size() / 3 << ' ' << mesh.faces.size() / 3 << " 0\n";
    for (std::size_t i = 0; i < mesh.xyz.size(); i += 3)
      off << mesh.xyz[i] << ' ' << mesh.xyz[i + 1] << ' ' << mesh.xyz[i + 2] << '\n';
    for (std::size_t i = 0; i < mesh.faces.size(); i += 3)
      off << "3 " << mesh.faces[i] << ' ' << mesh.faces[i + 1] << ' ' << mesh.faces[i + 2] << '\n';
  }
  SourceSpec spec;
  spec.path = tmp.file("ellipsoid.off");
  spec.resolution = 96;
  const LoadedSource src = load_source(spec);
  EXPECT_EQ(src.kind, "mesh");
  EXPECT_TRUE(src.notices.empty()) << src.notices.front();  // closed manifold: signed distance
  ExtractionOptions o;
  o.flat_curvature = src.flat_curvature;
  ExtractionResult r = extract_ridges(src.surface, o);
  to_world(r, nullptr, src.world_from_field, std::nullopt);
  expect_ellipsoid_umbilics(r, 0.06);  // voxel 6/96 = 0.0625
}

// Facets larger than the knot spacing (a projected icosphere, 5120 triangles) leave no ridges in
// the fitted field: the ellipsoid's six ridges and four umbilics, each of the first two within a
// hundredth of the diagonal.
TEST(MeshSource, FacetsLeaveNoRidges) {
  const LoadedSource src = mesh_to_surface(ellipsoid_mesh(4), SourceSpec{});
  ExtractionOptions o;
  o.min_confidence = 0.5;
  ExtractionResult r = extract_ridges(src.surface, options_for_source(o, src));
  to_world(r, nullptr, src.world_from_field, std::nullopt);
  EXPECT_LE(r.ridges.size(), 10u);
  expect_ellipsoid_umbilics(r, 0.075);
}

TEST(VolumeFiles, NrrdToVdbRoundTripsToTheSameField) {
  TempDir tmp;
  // A smooth density on a 48 x 40 x 32 grid, spacing (0.5, 0.25, 1), as detached NRRD.
  const int n[3] = {48, 40, 32};
  std::vector<float> values;
  for (int k = 0; k < n[2]; ++k)
    for (int j = 0; j < n[1]; ++j)
      for (int i = 0; i < n[0]; ++i)
        values.push_back(static_cast<float>(
            std::exp(-0.003 * ((i - 24) * (i - 24) + (j - 20) * (j - 20) + (k - 16) * (k - 16)))));
  {
    std::ofstream raw(tmp.file("blob.raw"), std::ios::binary);
    raw.write(reinterpret_cast<const char*>(values.data()), values.size() * sizeof(float));
    std::ofstream hdr(tmp.file("blob.nhdr"));
    hdr << "NRRD0004\ntype: float\ndimension: 3\nsizes: 48 40 32\nspacings: 0.5 0.25 1\n"
           "endian: little\nencoding: raw\ndata file: blob.raw\n";
  }
  SourceSpec nrrd;
  nrrd.path = tmp.file("blob.nhdr");
  nrrd.iso = 0.5;
  const LoadedSource a = load_source(nrrd);
  EXPECT_EQ(a.surface.interior, Interior::Above);
  convert_to_vdb(nrrd, tmp.file("blob.vdb"));
  SourceSpec vdb = nrrd;
  vdb.path = tmp.file("blob.vdb");
  const LoadedSource b = load_source(vdb);
  std::mt19937_64 rng(5);
  // Away from the clamped ends of the dense grid's knot vectors (the VDB's extend past it).
  std::uniform_real_distribution<double> u(0.35, 0.65);
  const Box d = a.surface.field->domain();
  for (int i = 0; i < 50; ++i) {
    const Vec3 p{d.lo.x + u(rng) * (d.hi.x - d.lo.x), d.lo.y + u(rng) * (d.hi.y - d.lo.y),
                 d.lo.z + u(rng) * (d.hi.z - d.lo.z)};
    const Vec3 world = a.world_from_field.apply(p);
    const double fa = a.surface.field->value(p);
    const double fb = b.surface.field->value(to_field(b.world_from_field, world));
    EXPECT_NEAR(fa, fb, 1e-12);
  }
}

TEST(RealData, SharedVolumesMeshesAndPointsLoad) {
  const fs::path data = shared_data();
  if (data.empty()) GTEST_SKIP() << "../shared/data is not here (a user's clone has none)";
  const VolumeData ct = read_nrrd((data / "volumes/cranium_ct_int16_256x256x108.nhdr").string());
  EXPECT_EQ(ct.grid.size, (Index3{256, 256, 108}));
  EXPECT_NEAR(ct.grid.spacing.z, 1.5, 1e-12);
  const VolumeData mri = read_nifti((data / "volumes/ch2bet.nii.gz").string());
  EXPECT_EQ(mri.grid.size, (Index3{181, 217, 181}));
  // 69,451 triangles; assimp merges the file's duplicated vertex positions.
  EXPECT_EQ(read_mesh_file((data / "meshes/bunny.ply").string()).faces.size() / 3, 69451u);
  EXPECT_EQ(read_point_file((data / "points/kitten.xyz").string()).size(), 5210u);
  SourceSpec nucleon;
  nucleon.path = (data / "volumes/nucleon.nhdr").string();
  nucleon.iso = 100;
  const LoadedSource src = load_source(nucleon);
  const ExtractionResult r = extract_ridges(src.surface);
  EXPECT_GT(r.ridges.size(), 10u);
  for (const Ridge& ridge : r.ridges)
    for (double res : ridge.residual) EXPECT_LE(res, 1e-6);
}

std::string error_of(const SourceSpec& spec) {
  try {
    load_source(spec);
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

TEST(RealDataBadInput, IsRefusedWithClearMessages) {
  TempDir tmp;
  SourceSpec spec;
  spec.path = tmp.file("missing.vdb");
  EXPECT_NE(error_of(spec).find("no such file"), std::string::npos);
  {
    std::ofstream junk(tmp.file("junk.vdb"));
    junk << "this is not a VDB file";
  }
  spec.path = tmp.file("junk.vdb");
  EXPECT_NE(error_of(spec).find("not a readable VDB"), std::string::npos);

  openvdb::initialize();
  auto vec = openvdb::Vec3SGrid::create();
  vec->setName("velocity");
  vec->tree().setValue(openvdb::Coord(0, 0, 0), openvdb::Vec3s(1, 0, 0));
  write_grid(vec, tmp.file("vector.vdb"));
  spec.path = tmp.file("vector.vdb");
  EXPECT_NE(error_of(spec).find("no scalar grid"), std::string::npos);
  spec.grid = "velocity";
  EXPECT_NE(error_of(spec).find("only scalar grids"), std::string::npos);
  write_grid(ellipsoid_level_set(0.2), tmp.file("e.vdb"));
  spec.path = tmp.file("e.vdb");
  spec.grid = "density";
  const std::string listed = error_of(spec);
  EXPECT_NE(listed.find("no grid named 'density'"), std::string::npos);
  EXPECT_NE(listed.find("surface (float, level set)"), std::string::npos) << listed;

  SourceSpec mesh_spec;
  TriangleMesh empty;
  EXPECT_THROW(mesh_to_surface(empty, mesh_spec), Error);
  TriangleMesh bad = ellipsoid_mesh(1);
  bad.xyz[4] = std::nanf("");
  EXPECT_THROW(mesh_to_surface(bad, mesh_spec), Error);
  TriangleMesh bad_index = ellipsoid_mesh(1);
  bad_index.faces[7] = 100000;
  EXPECT_THROW(mesh_to_surface(bad_index, mesh_spec), Error);
  TriangleMesh degenerate = ellipsoid_mesh(2);
  degenerate.faces.insert(degenerate.faces.end(), {0, 0, 1});
  const LoadedSource with_degenerate = mesh_to_surface(degenerate, mesh_spec);
  bool noted = false;
  for (const std::string& n : with_degenerate.notices)
    noted |= n.find("degenerate") != std::string::npos;
  EXPECT_TRUE(noted);
  SourceSpec huge;
  huge.resolution = 4096;
  try {
    mesh_to_surface(ellipsoid_mesh(3), huge);
    FAIL() << "expected the memory estimate to refuse";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("GB"), std::string::npos) << e.what();
  }
  SourceSpec unsupported;
  unsupported.path = tmp.file("e.vdb.txt");
  { std::ofstream(unsupported.path) << "x"; }
  EXPECT_NE(error_of(unsupported).find("unsupported file type"), std::string::npos);
}

}  // namespace
}  // namespace ridges

namespace ridges {
namespace {

// A detached NRRD of n^3 float samples from `value(i, j, k)`.
template <typename F>
std::string write_nrrd(TempDir& tmp, const std::string& name, int n, F&& value) {
  std::vector<float> values;
  for (int k = 0; k < n; ++k)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) values.push_back(static_cast<float>(value(i, j, k)));
  std::ofstream raw(tmp.file(name + ".raw"), std::ios::binary);
  raw.write(reinterpret_cast<const char*>(values.data()), values.size() * sizeof(float));
  std::ofstream hdr(tmp.file(name + ".nhdr"));
  hdr << "NRRD0004\ntype: float\ndimension: 3\nsizes: " << n << ' ' << n << ' ' << n
      << "\nendian: little\nencoding: raw\ndata file: " << name << ".raw\n";
  return tmp.file(name + ".nhdr");
}

// Issue 13's silent wrong answers, each refused now with a message (each gave a result before).
TEST(HostileInput, ConstantAndNonFiniteVolumesAreRefused) {
  TempDir tmp;
  SourceSpec constant;
  constant.path = write_nrrd(tmp, "constant", 16, [](int, int, int) { return 7.0; });
  const LoadedSource flat = load_source(constant);  // iso: mid-range, the constant itself
  try {
    extract_ridges(flat.surface);
    FAIL() << "a constant volume gave a result";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("constant"), std::string::npos) << e.what();
  }

  SourceSpec with_nan;
  with_nan.path = write_nrrd(tmp, "nan", 16, [](int i, int j, int k) {
    return i == 5 && j == 6 && k == 7 ? NAN : double(i + j + k);
  });
  EXPECT_NE(error_of(with_nan).find("NaN"), std::string::npos) << error_of(with_nan);
  EXPECT_THROW(convert_to_vdb(with_nan, tmp.file("nan.vdb")), Error);

  auto grid = ellipsoid_level_set(0.1);
  grid->tree().setValue(openvdb::Coord(30, 0, 0), std::numeric_limits<float>::infinity());
  write_grid(grid, tmp.file("inf.vdb"));
  SourceSpec inf_vdb;
  inf_vdb.path = tmp.file("inf.vdb");
  EXPECT_NE(error_of(inf_vdb).find("infinite"), std::string::npos) << error_of(inf_vdb);
}

TEST(HostileInput, PointLinesThatDoNotParseAreErrors) {
  TempDir tmp;
  for (const char* bad : {"nan 0 0", "1 inf 0", "1e999 0 0", "one two three", "1 2"}) {
    {
      std::ofstream f(tmp.file("p.xyz"));
      f << "# points\n0 0 0\n\n1 0 0 0 0 1\n" << bad << "\n0 1 0\n";
    }
    try {
      read_point_file(tmp.file("p.xyz"));
      FAIL() << "'" << bad << "' was skipped";
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find("p.xyz:5:"), std::string::npos) << e.what();
    }
  }
  {
    std::ofstream f(tmp.file("p.xyz"));
    f << "# points\n0 0 0\n\n1 0 0 0 0 1   # a comment\n";
  }
  EXPECT_EQ(read_point_file(tmp.file("p.xyz")).size(), 2u);
}

TEST(HostileInput, RawSizeThatWrapsAroundIsRefused) {
  TempDir tmp;
  { std::ofstream empty(tmp.file("empty.raw")); }
  SourceSpec spec;
  spec.path = tmp.file("empty.raw");
  spec.raw.size = {4194304, 4194304, 1048576};  // the product is 2^64: 0 when it wraps
  spec.raw.type = "uint8";
  EXPECT_NE(error_of(spec).find("too large"), std::string::npos) << error_of(spec);
  EXPECT_THROW(convert_to_vdb(spec, tmp.file("empty.vdb")), Error);
}

// VDB grids that would overflow indices or exhaust memory are refused before any work (before:
// an int overflow in the coefficient gather, a 33 s allocation of the whole box, 5 GB for a tile).
TEST(HostileInput, VdbGridsBeyondTheLimitsAreRefusedUpFront) {
  TempDir tmp;
  openvdb::initialize();
  auto refused = [&](openvdb::FloatGrid::Ptr grid, const std::string& name) {
    write_grid(grid, tmp.file(name));
    SourceSpec spec;
    spec.path = tmp.file(name);
    spec.iso = 0.5;
    const auto t0 = std::chrono::steady_clock::now();
    const std::string message = error_of(spec);
    EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), 5.0);
    return message;
  };
  auto far_apart = openvdb::FloatGrid::create(0.0f);
  far_apart->tree().setValue(openvdb::Coord(0, 0, 0), 1.0f);
  far_apart->tree().setValue(openvdb::Coord(40000000, 0, 0), 1.0f);
  EXPECT_NE(refused(far_apart, "far.vdb").find("span"), std::string::npos);
  auto edge = openvdb::FloatGrid::create(0.0f);
  edge->tree().setValue(openvdb::Coord(2147483600, 0, 0), 1.0f);
  EXPECT_NE(refused(edge, "edge.vdb").find("2^30"), std::string::npos);
  auto tile = openvdb::FloatGrid::create(0.0f);
  tile->tree().addTile(3, openvdb::Coord(0, 0, 0), 1.0f, true);  // one active 4096^3 tile
  ASSERT_GT(tile->activeVoxelCount(), 1000000000ull);
  EXPECT_NE(refused(tile, "tile.vdb").find("active voxels"), std::string::npos);
}

// Far from the origin the digits stay (before: at 1e6 the umbilics vanished, because the origin
// went into the knots or the Bernstein conversion): the same surface moved by 1e6 gives the same
// umbilics, moved.
TEST(HostileInput, SurfacesFarFromTheOriginKeepTheirUmbilics) {
  const double shift = 1e6;
  SourceSpec near, far;
  near.polynomial = "x^2/9+y^2/4+z^2-1";
  near.box = Box{{-3.3, -2.2, -1.1}, {3.3, 2.2, 1.1}};
  far.polynomial = "(x-1e6)^2/9+(y-1e6)^2/4+(z-1e6)^2-1";
  far.box = Box{{shift - 3.3, shift - 2.2, shift - 1.1}, {shift + 3.3, shift + 2.2, shift + 1.1}};
  ExtractionResult a = extract_ridges(load_source(near).surface);
  const LoadedSource far_source = load_source(far);
  ExtractionResult b = extract_ridges(far_source.surface);
  to_world(b, nullptr, far_source.world_from_field, std::nullopt);
  ASSERT_EQ(a.umbilics.size(), 4u);
  ASSERT_EQ(b.umbilics.size(), 4u);
  // Written out, the far polynomial's constant term is 1e12/9, whose rounding (1.5e-5) moves the
  // surface itself: the umbilics agree to what the input's digits define.
  for (std::size_t i = 0; i < 4; ++i)
    EXPECT_LT(norm(b.umbilics[i].position - Vec3{shift, shift, shift} - a.umbilics[i].position),
              1e-4);
  EXPECT_EQ(a.ridges.size(), b.ridges.size());

  // A dense volume with its origin at 1e6: the field of f = x^2/9 + y^2/4 + z^2 sampled at 0.1.
  TempDir tmp;
  const int n[3] = {71, 51, 31};
  std::vector<float> values;
  for (int k = 0; k < n[2]; ++k)
    for (int j = 0; j < n[1]; ++j)
      for (int i = 0; i < n[0]; ++i) {
        const double x = -3.5 + 0.1 * i, y = -2.5 + 0.1 * j, z = -1.5 + 0.1 * k;
        values.push_back(static_cast<float>(x * x / 9 + y * y / 4 + z * z));
      }
  {
    std::ofstream raw(tmp.file("e.raw"), std::ios::binary);
    raw.write(reinterpret_cast<const char*>(values.data()), values.size() * sizeof(float));
  }
  auto volume = [&](double origin) {
    SourceSpec spec;
    spec.path = tmp.file("e.raw");
    spec.raw.size = {n[0], n[1], n[2]};
    spec.raw.type = "float32";
    spec.raw.spacing = {0.1, 0.1, 0.1};
    spec.raw.origin = {origin - 3.5, origin - 2.5, origin - 1.5};
    spec.iso = 1.0;
    spec.interior = Interior::Below;
    const LoadedSource src = load_source(spec);
    ExtractionResult r = extract_ridges(src.surface);
    to_world(r, nullptr, src.world_from_field, std::nullopt);
    return r;
  };
  const ExtractionResult c = volume(0), d = volume(shift);
  ASSERT_EQ(c.umbilics.size(), 4u);
  ASSERT_EQ(d.umbilics.size(), c.umbilics.size());
  for (std::size_t i = 0; i < c.umbilics.size(); ++i)
    EXPECT_LT(norm(d.umbilics[i].position - Vec3{shift, shift, shift} - c.umbilics[i].position),
              1e-6);
}

}  // namespace
}  // namespace ridges
