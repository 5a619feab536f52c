// CGAL Ridges_3 comparator for bench/vs_cgal.py: reads an OFF triangle mesh, fits a degree-3 jet
// (Monge form of degree 3) over each vertex's 2-ring (more rings where it has fewer than the 10
// points a cubic needs, as CGAL's example does), then extracts max, min and crest ridges
// (Ridge_order_3) and umbilics. Prints one JSON object: counts and its own stage times.
// Built on its own (bench/vs_cgal/CMakeLists.txt); CI does not install CGAL.
#include <CGAL/Monge_via_jet_fitting.h>
#include <CGAL/Ridges.h>
#include <CGAL/Simple_cartesian.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/Umbilics.h>

#include <chrono>
#include <cstdio>
#include <fstream>
#include <iterator>
#include <memory>
#include <vector>

namespace {

using Kernel = CGAL::Simple_cartesian<double>;
using Point = Kernel::Point_3;
using Vector = Kernel::Vector_3;
using Mesh = CGAL::Surface_mesh<Point>;
using Vertex = Mesh::Vertex_index;
using FtMap = Mesh::Property_map<Vertex, double>;
using VectorMap = Mesh::Property_map<Vertex, Vector>;
using Monge_fit = CGAL::Monge_via_jet_fitting<Kernel>;
using Ridge_line = CGAL::Ridge_line<Mesh>;
using Ridges = CGAL::Ridge_approximation<Mesh, FtMap, VectorMap>;
using Umbilic = CGAL::Umbilic<Mesh>;
using Umbilics = CGAL::Umbilic_approximation<Mesh, FtMap, VectorMap>;

constexpr int kRings = 2;
constexpr unsigned kFittingDegree = 3;
constexpr unsigned kMongeDegree = 3;
constexpr double kUmbilicPatch = 2.0;  // patch radius in 1-ring sizes, CGAL's example default
constexpr std::size_t kMinPoints = (kFittingDegree + 1) * (kFittingDegree + 2) / 2;

double seconds_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

// Breadth-first rings by vertex index; a stamp per vertex instead of a map keeps the gathering
// from dominating the jet fits.
class Rings {
 public:
  explicit Rings(const Mesh& mesh) : mesh_(mesh), stamp_(mesh.number_of_vertices(), 0) {}

  // Returns the number of rings taken: at least `rings`, more until `min_points` are gathered.
  int collect(Vertex v, int rings, std::size_t min_points, std::vector<Point>& points) {
    ++visit_;
    points.clear();
    front_.assign(1, v);
    stamp_[v] = visit_;
    points.push_back(mesh_.point(v));
    int ring = 0;
    for (; (ring < rings || points.size() < min_points) && !front_.empty(); ++ring) {
      next_.clear();
      for (Vertex u : front_) {
        for (Vertex w : mesh_.vertices_around_target(mesh_.halfedge(u))) {
          if (stamp_[w] == visit_) continue;
          stamp_[w] = visit_;
          next_.push_back(w);
          points.push_back(mesh_.point(w));
        }
      }
      front_.swap(next_);
    }
    return ring;
  }

 private:
  const Mesh& mesh_;
  std::vector<unsigned> stamp_;
  unsigned visit_ = 0;
  std::vector<Vertex> front_, next_;
};

// Only the sign matters: it orients the Monge frame so that k1 >= k2 agrees with the mesh's
// outward side, as Ridge_approximation expects.
Vector vertex_normal(const Mesh& mesh, Vertex v) {
  Vector sum(0, 0, 0);
  for (auto h : mesh.halfedges_around_target(mesh.halfedge(v))) {
    if (mesh.is_border(h)) continue;
    const Point& a = mesh.point(mesh.source(h));
    const Point& b = mesh.point(mesh.target(h));
    const Point& c = mesh.point(mesh.target(mesh.next(h)));
    sum = sum + CGAL::cross_product(b - a, c - b);
  }
  return sum;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: %s MESH.off\n", argv[0]);
    return 2;
  }
  const auto start = std::chrono::steady_clock::now();
  Mesh mesh;
  std::ifstream in(argv[1]);
  if (!in || !CGAL::IO::read_OFF(in, mesh) || mesh.is_empty() || !CGAL::is_triangle_mesh(mesh)) {
    std::fprintf(stderr, "%s: cannot read a triangle mesh from %s\n", argv[0], argv[1]);
    return 1;
  }
  // Umbilic_approximation walks every vertex's ring, even an unused one's (bunny has some).
  for (Vertex v : mesh.vertices())
    if (mesh.is_isolated(v)) mesh.remove_vertex(v);
  mesh.collect_garbage();
  const double read_s = seconds_since(start);

  auto k1 = mesh.add_property_map<Vertex, double>("v:k1", 0).first;
  auto k2 = mesh.add_property_map<Vertex, double>("v:k2", 0).first;
  auto b0 = mesh.add_property_map<Vertex, double>("v:b0", 0).first;
  auto b3 = mesh.add_property_map<Vertex, double>("v:b3", 0).first;
  // P1, P2 are read only with Ridge_order_4; they stay zero here.
  auto p1 = mesh.add_property_map<Vertex, double>("v:P1", 0).first;
  auto p2 = mesh.add_property_map<Vertex, double>("v:P2", 0).first;
  auto d1 = mesh.add_property_map<Vertex, Vector>("v:d1", Vector(0, 0, 0)).first;
  auto d2 = mesh.add_property_map<Vertex, Vector>("v:d2", Vector(0, 0, 0)).first;

  auto phase = std::chrono::steady_clock::now();
  Rings rings(mesh);
  std::vector<Point> points;
  // A vertex left without a frame (all zero) breaks Ridge_approximation's assumption that a
  // triangle has 0 or 2 crossed edges, and it crashes (max-planck has a valence-3 vertex whose
  // 2-ring holds 9 points).
  std::size_t wider = 0, too_few = 0;
  for (Vertex v : mesh.vertices()) {
    if (rings.collect(v, kRings, kMinPoints, points) > kRings) ++wider;
    if (points.size() < kMinPoints) {  // a tiny component; its vertices stay at zero
      ++too_few;
      continue;
    }
    Monge_fit fit;
    Monge_fit::Monge_form monge = fit(points.begin(), points.end(), kFittingDegree, kMongeDegree);
    monge.comply_wrt_given_normal(vertex_normal(mesh, v));
    d1[v] = monge.maximal_principal_direction();
    d2[v] = monge.minimal_principal_direction();
    k1[v] = monge.coefficients()[0];
    k2[v] = monge.coefficients()[1];
    b0[v] = monge.coefficients()[2];
    b3[v] = monge.coefficients()[5];
  }
  const double jets_s = seconds_since(phase);

  phase = std::chrono::steady_clock::now();
  std::vector<Ridge_line*> max_lines, min_lines, crest_lines;
  Ridges ridges(mesh, k1, k2, b0, b3, d1, d2, p1, p2);
  ridges.compute_max_ridges(std::back_inserter(max_lines), CGAL::Ridge_order_3);
  ridges.compute_min_ridges(std::back_inserter(min_lines), CGAL::Ridge_order_3);
  ridges.compute_crest_ridges(std::back_inserter(crest_lines), CGAL::Ridge_order_3);
  const double ridges_s = seconds_since(phase);

  phase = std::chrono::steady_clock::now();
  std::vector<Umbilic*> umbilics;
  Umbilics(mesh, k1, k2, d1, d2).compute(std::back_inserter(umbilics), kUmbilicPatch);
  const double umbilics_s = seconds_since(phase);
  const double total_s = seconds_since(start);

  // CGAL hands out owning raw pointers; a line's points are the edges it crosses.
  auto points_of = [](std::vector<Ridge_line*>& lines) {
    std::size_t n = 0;
    for (Ridge_line* line : lines) {
      n += line->line()->size();
      delete line;
    }
    return n;
  };
  const std::size_t max_points = points_of(max_lines), min_points = points_of(min_lines);
  const std::size_t crest_points = points_of(crest_lines);
  for (Umbilic* u : umbilics) delete u;

  std::printf(
      "{\"vertices\": %zu, \"faces\": %zu, \"wider_than_2_rings\": %zu, \"too_few_points\": %zu,\n"
      " \"ridges\": {\"max\": %zu, \"min\": %zu, \"crest\": %zu},\n"
      " \"points\": {\"max\": %zu, \"min\": %zu, \"crest\": %zu},\n"
      " \"umbilics\": %zu,\n"
      " \"seconds\": {\"read\": %.4f, \"jets\": %.4f, \"ridges\": %.4f, \"umbilics\": %.4f, "
      "\"total\": %.4f}}\n",
      static_cast<std::size_t>(mesh.number_of_vertices()),
      static_cast<std::size_t>(mesh.number_of_faces()), wider, too_few, max_lines.size(),
      min_lines.size(), crest_lines.size(), max_points, min_points, crest_points, umbilics.size(),
      read_s, jets_s, ridges_s, umbilics_s, total_s);
  return 0;
}
