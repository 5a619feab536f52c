#include "ridges/extract/seeds.hpp"
#include "ridges/extract/angles.hpp"

#include <tbb/parallel_for.h>

#include <array>
#include <cmath>
#include <unordered_map>

#include "ridges/extract/cancel.hpp"
#include "ridges/extract/umbilics.hpp"
#include "ridges/monge_jet.hpp"
#include "ridges/surface_projection.hpp"

namespace ridges {

namespace {

// Cube topology: vertex v has offsets (v & 1, v >> 1 & 1, v >> 2 & 1).
constexpr int kAxisBit[3] = {1, 2, 4};

struct Sample {
  Vec3 p;
  MongeJet m;
  bool valid = false;
  bool umbilic_like = false;
};

// Root of g on [0, 1] with g(0) = g0, g(1) = g1 of opposite signs (Illinois regula falsi).
template <typename G>
double edge_root(G&& g, double g0, double g1) {
  double a = 0, b = 1, fa = g0, fb = g1;
  int side = 0;
  for (int it = 0; it < 60 && b - a > 1e-12; ++it) {
    const double c = (a * fb - b * fa) / (fb - fa);
    const double fc = g(c);
    if (fc == 0) return c;
    if ((fc < 0) == (fb < 0)) {
      b = c;
      fb = fc;
      if (side == -1) fa *= 0.5;
      side = -1;
    } else {
      a = c;
      fa = fc;
      if (side == 1) fb *= 0.5;
      side = 1;
    }
  }
  return std::abs(fa) < std::abs(fb) ? a : b;
}

// Newton on grad_S k_i = 0 with a finite-difference Jacobian. grad_S k1 = b0 t1 + b1 t2 and
// grad_S k2 = b2 t1 + b3 t2 do not depend on the orientation of t1, t2.
Vec3 curvature_gradient(const MongeJet& m, Curvature c) {
  return c == Curvature::Max ? m.b[0] * m.t1 + m.b[1] * m.t2 : m.b[2] * m.t1 + m.b[3] * m.t2;
}

std::optional<Vec3> locate_critical_point(const Surface& s, Vec3 start, Curvature c,
                                          double max_travel, double tolerance, double fd) {
  Vec3 p = start;
  for (int it = 0; it < 25; ++it) {
    MongeJet m;
    if (!compute_monge_jet(s.field->evaluate(p, 4), s.interior, m)) return std::nullopt;
    const Vec3 e[2] = {m.t1, m.t2};
    const Vec3 g = curvature_gradient(m, c);
    double J[2][2];
    for (int col = 0; col < 2; ++col) {
      MongeJet mp, mm;
      if (!compute_monge_jet(s.field->evaluate(p + fd * e[col], 4), s.interior, mp) ||
          !compute_monge_jet(s.field->evaluate(p - fd * e[col], 4), s.interior, mm))
        return std::nullopt;
      const Vec3 dg = (1.0 / (2 * fd)) * (curvature_gradient(mp, c) - curvature_gradient(mm, c));
      J[0][col] = dot(dg, e[0]);
      J[1][col] = dot(dg, e[1]);
    }
    const double det = J[0][0] * J[1][1] - J[0][1] * J[1][0];
    if (!(std::abs(det) > 0)) return std::nullopt;
    const double r0 = dot(g, e[0]), r1 = dot(g, e[1]);
    const double dx = -(J[1][1] * r0 - J[0][1] * r1) / det;
    const double dy = -(-J[1][0] * r0 + J[0][0] * r1) / det;
    ProjectionResult r = try_project_to_surface(s, p + dx * e[0] + dy * e[1]);
    if (!r.point) return std::nullopt;
    p = *r.point;
    if (norm(p - start) > max_travel) return std::nullopt;
    if (std::hypot(dx, dy) < tolerance) return p;
  }
  return std::nullopt;
}

struct UnitResult {
  std::vector<CrossingSeed> crossings;
  std::vector<CriticalPointSeed> critical_points;
  std::vector<Vec3> umbilics;
  long long sub_cells = 0, samples = 0, zero_gradient = 0, umbilic_like = 0;
  long long ridge_everywhere[2] = {0, 0};
};

// One work unit: a knot-span cell's sub-cells in z layers [k0, k1).
struct Unit {
  Index3 cell;
  Index3 subdivisions;
  int k0, k1;
};

class UnitSampler {
 public:
  UnitSampler(const Surface& s, const SeedOptions& o, const Unit& u, UnitResult& out)
      : s_(s), o_(o), u_(u), out_(out) {
    const BSplineField& f = *s.field;
    for (int a = 0; a < 3; ++a) {
      const KnotVector& kv = f.knots(a);
      const int span = kv.cell_span(u.cell[a]);
      lo_[a] = kv.knots()[span];
      size_[a] = kv.knots()[span + 1] - lo_[a];
    }
    n_ = {u.subdivisions[0] + 1, u.subdivisions[1] + 1, u.k1 - u.k0 + 1};
    values_.resize(static_cast<std::size_t>(n_[0]) * n_[1] * n_[2]);
    for (int k = 0; k < n_[2]; ++k)
      for (int j = 0; j < n_[1]; ++j)
        for (int i = 0; i < n_[0]; ++i)
          values_[lattice(i, j, k)] = f.value(vertex(i, j, k)) - s.iso;
  }

  void run() {
    for (int k = 0; k + 1 < n_[2]; ++k) {
      check_cancel(o_.cancel);
      for (int j = 0; j + 1 < n_[1]; ++j)
        for (int i = 0; i + 1 < n_[0]; ++i) sub_cell(i, j, k);
    }
  }

 private:
  std::size_t lattice(int i, int j, int k) const {
    return static_cast<std::size_t>(i) + n_[0] * (static_cast<std::size_t>(j) + n_[1] * k);
  }
  Vec3 vertex(int i, int j, int k) const {
    const int idx[3] = {i, j, k + u_.k0};
    Vec3 p;
    for (int a = 0; a < 3; ++a) {
      const int n = u_.subdivisions[a];
      if (idx[a] == 0 || idx[a] == n) {
        p[a] = idx[a] == 0 ? lo_[a] : lo_[a] + size_[a];
        continue;
      }
      // Interior planes are jittered by up to 15% of a sub-cell, so that the symmetry planes of
      // a symmetric box (where ridges and umbilics like to sit) are not sampling planes.
      const double golden = 0.6180339887498949;
      const double jitter = 0.3 * (std::fmod(idx[a] * golden + 0.37 * (a + 1), 1.0) - 0.5);
      p[a] = lo_[a] + (idx[a] + jitter) / n * size_[a];
    }
    return p;
  }

  // The surface sample on the lattice edge from (i, j, k) along `axis`, computed once.
  int edge_sample(int i, int j, int k, int axis) {
    const std::size_t key = lattice(i, j, k) * 3 + axis;
    auto it = edge_samples_.find(key);
    if (it != edge_samples_.end()) return it->second;
    const int d[3] = {axis == 0, axis == 1, axis == 2};
    const Vec3 p0 = vertex(i, j, k), p1 = vertex(i + d[0], j + d[1], k + d[2]);
    const double g0 = values_[lattice(i, j, k)],
                 g1 = values_[lattice(i + d[0], j + d[1], k + d[2])];
    const BSplineField& f = *s_.field;
    const double t =
        edge_root([&](double x) { return f.value(p0 + x * (p1 - p0)) - s_.iso; }, g0, g1);
    Sample sample;
    sample.p = p0 + t * (p1 - p0);
    sample.valid = compute_monge_jet(f.evaluate(sample.p, 4), s_.interior, sample.m) &&
                   sample.m.gradient_norm > o_.gradient_floor;
    ++out_.samples;
    if (!sample.valid) {
      ++out_.zero_gradient;
    } else {
      const MongeJet& m = sample.m;
      const double scale = std::abs(m.k1) + std::abs(m.k2) + 1.0 / o_.diagonal;
      sample.umbilic_like = m.k1 - m.k2 < 1e-6 * scale ||
                            std::max(std::abs(m.k1), std::abs(m.k2)) < o_.flat_curvature;
      if (sample.umbilic_like) ++out_.umbilic_like;
      for (int c = 0; c < 2; ++c)
        if (std::abs(c == 0 ? m.phi1 : m.phi2) < 1e-7 * scale * scale) ++out_.ridge_everywhere[c];
    }
    samples_.push_back(sample);
    const int id = static_cast<int>(samples_.size()) - 1;
    edge_samples_.emplace(key, id);
    return id;
  }

  void sub_cell(int i, int j, int k) {
    bool inside[8];
    int count = 0;
    for (int v = 0; v < 8; ++v) {
      inside[v] = values_[lattice(i + (v & 1), j + (v >> 1 & 1), k + (v >> 2 & 1))] >= 0;
      count += inside[v];
    }
    if (count == 0 || count == 8) return;
    ++out_.sub_cells;

    // Surface samples on the sub-cell's edges; edge (v, axis) starts at vertex v with bit 0.
    auto edge_id = [&](int v, int axis) { return v * 3 + axis; };
    std::array<int, 24> sample_of;
    sample_of.fill(-1);
    for (int v = 0; v < 8; ++v)
      for (int axis = 0; axis < 3; ++axis) {
        if (v & kAxisBit[axis]) continue;
        if (inside[v] == inside[v | kAxisBit[axis]]) continue;
        sample_of[edge_id(v, axis)] =
            edge_sample(i + (v & 1), j + (v >> 1 & 1), k + (v >> 2 & 1), axis);
      }

    // Pair the samples on each face into segments: the surface's trace on the face.
    std::vector<std::array<int, 2>> segments;
    for (int axis = 0; axis < 3; ++axis)
      for (int side = 0; side < 2; ++side) {
        const int b = (axis + 1) % 3, c = (axis + 2) % 3;
        int corner[4];
        const int base = side ? kAxisBit[axis] : 0;
        corner[0] = base;
        corner[1] = base | kAxisBit[b];
        corner[2] = base | kAxisBit[b] | kAxisBit[c];
        corner[3] = base | kAxisBit[c];
        int hits[4], h = 0;
        for (int e = 0; e < 4; ++e) {
          const int v0 = corner[e], v1 = corner[(e + 1) % 4];
          const int v = std::min(v0, v1);
          const int along = (v0 ^ v1) == kAxisBit[b] ? b : c;
          const int id = sample_of[edge_id(v, along)];
          hits[e] = id;
          h += id >= 0;
        }
        if (h == 2) {
          int pair[2], q = 0;
          for (int e = 0; e < 4; ++e)
            if (hits[e] >= 0) pair[q++] = hits[e];
          segments.push_back({pair[0], pair[1]});
        } else if (h == 4) {
          // Ambiguous face: the face centre decides which corners are cut off.
          const Vec3 centre =
              0.5 *
              (vertex(i + (corner[0] & 1), j + (corner[0] >> 1 & 1), k + (corner[0] >> 2 & 1)) +
               vertex(i + (corner[2] & 1), j + (corner[2] >> 1 & 1), k + (corner[2] >> 2 & 1)));
          const bool centre_inside = s_.field->value(centre) - s_.iso >= 0;
          if (inside[corner[0]] == centre_inside) {  // corners 1 and 3 are cut off
            segments.push_back({hits[0], hits[1]});
            segments.push_back({hits[2], hits[3]});
          } else {  // corners 0 and 2 are cut off
            segments.push_back({hits[3], hits[0]});
            segments.push_back({hits[1], hits[2]});
          }
        }
      }

    // Chain the segments into loops (every sample lies on two faces).
    std::vector<bool> used(segments.size(), false);
    for (std::size_t first = 0; first < segments.size(); ++first) {
      if (used[first]) continue;
      std::vector<int> loop{segments[first][0]};
      int current = segments[first][1];
      used[first] = true;
      bool closed = false;
      for (std::size_t guard = 0; guard <= segments.size(); ++guard) {
        if (current == loop.front()) {
          closed = true;
          break;
        }
        loop.push_back(current);
        bool advanced = false;
        for (std::size_t s = 0; s < segments.size(); ++s) {
          if (used[s]) continue;
          if (segments[s][0] == current || segments[s][1] == current) {
            current = segments[s][0] == current ? segments[s][1] : segments[s][0];
            used[s] = true;
            advanced = true;
            break;
          }
        }
        if (!advanced) break;
      }
      if (closed && loop.size() >= 3) process_loop(loop, i, j, k);
    }
  }

  void process_loop(const std::vector<int>& loop, int i, int j, int k) {
    Vec3 normal_sum{}, centroid{};
    bool any_umbilic_like = false;
    for (int id : loop) {
      if (!samples_[id].valid) return;
      normal_sum = normal_sum + samples_[id].m.normal;
      centroid = centroid + samples_[id].p;
      any_umbilic_like |= samples_[id].umbilic_like;
    }
    centroid = (1.0 / loop.size()) * centroid;
    if (norm(normal_sum) < 0.5 * loop.size()) return;  // the surface folds within the sub-cell
    const Vec3 n = normalized(normal_sum);
    Vec3 e1 = std::abs(n.x) < 0.9 ? Vec3{1, 0, 0} : Vec3{0, 1, 0};
    e1 = normalized(e1 - dot(e1, n) * n);
    const Vec3 e2 = cross(n, e1);
    const Vec3 d0 = vertex(i, j, k), d1 = vertex(i + 1, j + 1, k + 1);
    const double cell_diagonal = norm(d1 - d0);
    const double newton_tolerance = 1e-12 * o_.diagonal;
    const std::size_t L = loop.size();

    for (int c = 0; c < 2; ++c) {
      if (!o_.curvature[c]) continue;
      const Curvature curvature = c == 0 ? Curvature::Max : Curvature::Min;
      // Ridge crossings between neighbours along the loop.
      for (std::size_t q = 0; q < L; ++q) {
        const Sample& a = samples_[loop[q]];
        const Sample& b = samples_[loop[(q + 1) % L]];
        if (a.umbilic_like || b.umbilic_like) continue;
        const Vec3 ta = c == 0 ? a.m.t1 : a.m.t2, tb = c == 0 ? b.m.t1 : b.m.t2;
        const double align = dot(ta, tb);
        if (std::abs(align) < 0.7) continue;  // directions turn too fast to compare signs
        const double phi_a = c == 0 ? a.m.phi1 : a.m.phi2;
        const double phi_b = (c == 0 ? b.m.phi1 : b.m.phi2) * (align < 0 ? -1 : 1);
        if ((phi_a < 0) != (phi_b < 0) && phi_a != 0 && phi_b != 0)
          out_.crossings.push_back({curvature, a.p, b.p, ta, phi_a, phi_b});
      }
      // A full turn of grad_S k_i around the loop encloses a critical point of k_i.
      double turning = 0;
      bool ambiguous = false;
      for (std::size_t q = 0; q < L; ++q) {
        const Vec3 ga = curvature_gradient(samples_[loop[q]].m, curvature);
        const Vec3 gb = curvature_gradient(samples_[loop[(q + 1) % L]].m, curvature);
        const double d = wrap_angle(
            std::atan2(dot(gb, e2), dot(gb, e1)) - std::atan2(dot(ga, e2), dot(ga, e1)), 2 * M_PI);
        ambiguous |= std::abs(d) > 0.8 * M_PI;
        turning += d;
      }
      // A critical point on or next to the loop splits its turn between neighbouring loops, or
      // makes one step's turn ambiguous: a low threshold catches it; Newton confirms or rejects.
      if ((std::abs(turning) > 0.4 * M_PI || ambiguous) && !any_umbilic_like) {
        ProjectionResult r = try_project_to_surface(s_, centroid);
        if (r.point) {
          auto p = locate_critical_point(s_, *r.point, curvature, 2 * cell_diagonal,
                                         newton_tolerance, 1e-5 * o_.diagonal);
          if (p) out_.critical_points.push_back({curvature, *p});
        }
      }
    }
    // A half turn of the t1 line field around the loop encloses an umbilic.
    if (!any_umbilic_like) {
      double turning = 0;
      bool ambiguous = false;
      for (std::size_t q = 0; q < L; ++q) {
        const Vec3 ta = samples_[loop[q]].m.t1, tb = samples_[loop[(q + 1) % L]].m.t1;
        const double d = wrap_angle(
            std::atan2(dot(tb, e2), dot(tb, e1)) - std::atan2(dot(ta, e2), dot(ta, e1)), M_PI);
        ambiguous |= std::abs(d) > 0.4 * M_PI;
        turning += d;
      }
      if (std::abs(turning) > 0.2 * M_PI || ambiguous) {  // low for the same reason as above
        ProjectionResult r = try_project_to_surface(s_, centroid);
        if (r.point) {
          auto p = locate_umbilic(s_, *r.point, 2 * cell_diagonal, newton_tolerance);
          if (p) out_.umbilics.push_back(*p);
        }
      }
    }
  }

  const Surface& s_;
  const SeedOptions& o_;
  const Unit& u_;
  UnitResult& out_;
  double lo_[3], size_[3];
  Index3 n_;
  std::vector<double> values_;
  std::vector<Sample> samples_;
  std::unordered_map<std::size_t, int> edge_samples_;
};

}  // namespace

SeedSet find_seeds(const Surface& s, const SurfaceCells& cells, const SeedOptions& options) {
  const BSplineField& f = *s.field;
  std::vector<Unit> units;
  for (const Index3& cell : cells.retained) {
    Index3 sub;
    for (int a = 0; a < 3; ++a) {
      const KnotVector& kv = f.knots(a);
      const int span = kv.cell_span(cell[a]);
      const double width = kv.knots()[span + 1] - kv.knots()[span];
      sub[a] = std::max(1, static_cast<int>(std::ceil(width / options.spacing - 1e-9)));
    }
    const int layers_per_unit = std::max(1, 4096 / std::max(1, sub[0] * sub[1]));
    for (int k0 = 0; k0 < sub[2]; k0 += layers_per_unit)
      units.push_back({cell, sub, k0, std::min(sub[2], k0 + layers_per_unit)});
  }
  std::vector<UnitResult> results(units.size());
  tbb::parallel_for(std::size_t{0}, units.size(), [&](std::size_t u) {
    UnitSampler sampler(s, options, units[u], results[u]);
    sampler.run();
  });
  SeedSet out;
  for (UnitResult& r : results) {
    out.crossings.insert(out.crossings.end(), r.crossings.begin(), r.crossings.end());
    out.critical_points.insert(out.critical_points.end(), r.critical_points.begin(),
                               r.critical_points.end());
    out.umbilics.insert(out.umbilics.end(), r.umbilics.begin(), r.umbilics.end());
    out.sub_cells += r.sub_cells;
    out.samples += r.samples;
    out.zero_gradient += r.zero_gradient;
    out.umbilic_like += r.umbilic_like;
    for (int c = 0; c < 2; ++c) out.ridge_everywhere[c] += r.ridge_everywhere[c];
  }
  return out;
}

}  // namespace ridges
