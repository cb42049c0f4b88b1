#include "meshloom/structured/hyperbolic_3d.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <sstream>
#include <string>

#include "internal/block_tridiagonal_3.hpp"
#include "internal/parallel.hpp"
#include "meshloom/errors.hpp"

namespace meshloom::structured {
namespace {

using internal::M3;
using internal::V3;

// One index direction of the patch: how many points, and what happens at its two ends.
struct Direction {
  std::size_t n = 0;
  bool periodic = false;
  PatchEdge lo = PatchEdge::Free, hi = PatchEdge::Free;
};

int plane_axis(PatchEdge e) {
  switch (e) {
    case PatchEdge::ConstantX: return 0;
    case PatchEdge::ConstantY: return 1;
    case PatchEdge::ConstantZ: return 2;
    case PatchEdge::Free:
    case PatchEdge::Pole: break;
  }
  return -1;
}

double component(V3 v, int axis) { return axis == 0 ? v.x : axis == 1 ? v.y : v.z; }
void set_component(V3& v, int axis, double value) { (axis == 0 ? v.x : axis == 1 ? v.y : v.z) = value; }
V3 mirror(V3 p, int axis, double plane) {
  set_component(p, axis, 2 * plane - component(p, axis));
  return p;
}
M3 mirror_matrix(int axis) {
  return M3::diagonal(axis == 0 ? -1 : 1, axis == 1 ? -1 : 1, axis == 2 ? -1 : 1);
}

const char* edge_name(bool hi, const char* direction) {
  static const char* names[2][2] = {{"i_min", "i_max"}, {"j_min", "j_max"}};
  return names[direction[0] == 'j'][hi];
}

struct Neighbours {
  V3 before, after;  // the point itself past a free edge, mirror images past a symmetry edge
  V3 tangent;        // d r / d index: centred, or second-order one-sided at a free edge
  bool one_sided = false;
};

// The patch's two index directions: each point's neighbours along either of them, with mirror
// images across symmetry planes and the point itself past a free edge (one-sided differences).
class Patch {
public:
  Patch(Direction di, Direction dj) : d_{di, dj} {}
  const Direction& direction(int d) const { return d_[d]; }
  std::size_t ni() const { return d_[0].n; }
  std::size_t nj() const { return d_[1].n; }
  std::size_t index(std::size_t i, std::size_t j) const { return i * nj() + j; }
  // Index of the neighbour of (i, j) at offset +-1 along direction d; at a non-periodic edge, the
  // point itself (free) or the inner neighbour (symmetry: the mirror image's index).
  std::size_t step(std::size_t i, std::size_t j, int d, int offset) const {
    std::size_t a = d == 0 ? i : j;
    const Direction& dir = d_[d];
    if (dir.periodic) {
      a = offset < 0 ? (a + dir.n - 1) % dir.n : (a + 1) % dir.n;
    } else if (offset < 0) {
      a = a > 0 ? a - 1 : (dir.lo == PatchEdge::Free ? 0 : 1);
    } else {
      a = a + 1 < dir.n ? a + 1 : (dir.hi == PatchEdge::Free ? a : a - 1);
    }
    return d == 0 ? index(a, j) : index(i, a);
  }
  Neighbours neighbours(const std::vector<V3>& r, std::size_t i, std::size_t j, int d) const {
    const std::size_t a = d == 0 ? i : j;
    const Direction& dir = d_[d];
    Neighbours nb{r[step(i, j, d, -1)], r[step(i, j, d, +1)], {}, false};
    const V3 self = r[index(i, j)];
    nb.tangent = 0.5 * (nb.after - nb.before);
    if (dir.periodic) return nb;
    // Second-order one-sided differences at free edges: the chord to the neighbour would tilt the
    // edge's normal by half the angle between them.
    auto second = [&](std::size_t b) { return d == 0 ? r[index(b, j)] : r[index(i, b)]; };
    if ((a == 0 && dir.lo == PatchEdge::Pole) || (a + 1 == dir.n && dir.hi == PatchEdge::Pole)) {
      nb.tangent = {};  // the pole's normal comes from its ring (see hyperbolic_3d)
      return nb;
    }
    if (a == 0) {
      if (dir.lo == PatchEdge::Free) {
        nb.one_sided = true;
        nb.tangent = dir.n > 2 ? 0.5 * (4.0 * nb.after - 3.0 * self - second(2)) : nb.after - self;
      } else {
        nb.before = mirror(nb.before, plane_axis(dir.lo), component(self, plane_axis(dir.lo)));
        nb.tangent = 0.5 * (nb.after - nb.before);
      }
    }
    if (a + 1 == dir.n) {
      if (dir.hi == PatchEdge::Free) {
        nb.one_sided = true;
        nb.tangent = dir.n > 2 ? 0.5 * (3.0 * self - 4.0 * nb.before + second(dir.n - 3)) : self - nb.before;
      } else {
        nb.after = mirror(nb.after, plane_axis(dir.hi), component(self, plane_axis(dir.hi)));
        nb.tangent = 0.5 * (nb.after - nb.before);
      }
    }
    return nb;
  }

private:
  Direction d_[2];
};

// Point b of the surface line a along direction d's edges (d = 0: the line i = a; d = 1: j = a).
const double* edge_point(const Grid2& surface, int d, std::size_t a, std::size_t b) {
  return d == 0 ? surface.at(a, b) : surface.at(b, a);
}

// Largest extent of the patch's bounding box: the scale of its tolerances.
double patch_size(const Grid2& surface) {
  double lo[3] = {1e300, 1e300, 1e300}, hi[3] = {-1e300, -1e300, -1e300};
  for (std::size_t k = 0; k < surface.ni * surface.nj; ++k)
    for (std::size_t c = 0; c < 3; ++c) {
      lo[c] = std::min(lo[c], surface.xyz[3 * k + c]);
      hi[c] = std::max(hi[c], surface.xyz[3 * k + c]);
    }
  return std::max({hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2]});
}

// The first of the edge line a's points (along direction d's edges) that is not where its first
// point is (to 1e-9 of the patch size, the tolerance of symmetry planes too), or 0 if all coincide.
std::size_t first_apart(const Grid2& surface, int d, std::size_t a, double size) {
  const std::size_t count = d == 0 ? surface.nj : surface.ni;
  for (std::size_t b = 1; b < count; ++b)
    if (!(distance(edge_point(surface, d, a, b), edge_point(surface, d, a, 0), 3) <= 1e-9 * size)) return b;
  return 0;
}

// The options with each free edge whose points coincide across a periodic direction made a pole:
// a latitude-longitude sphere marches as given.
Hyperbolic3dOptions with_poles(const Grid2& surface, Hyperbolic3dOptions o) {
  if (surface.dim != 3 || surface.ni < 3 || surface.nj < 3 || surface.xyz.size() != surface.ni * surface.nj * 3)
    return o;  // check_inputs names the problem
  const double size = patch_size(surface);
  const bool periodic[2] = {o.periodic_i, o.periodic_j};
  const std::size_t n[2] = {surface.ni, surface.nj};
  PatchEdge* edges[2][2] = {{&o.i_min, &o.i_max}, {&o.j_min, &o.j_max}};
  for (int d = 0; d < 2; ++d)
    for (int side = 0; side < 2; ++side) {
      if (periodic[d] || !periodic[1 - d] || *edges[d][side] != PatchEdge::Free) continue;
      if (size > 0 && first_apart(surface, d, side ? n[d] - 1 : 0, size) == 0) *edges[d][side] = PatchEdge::Pole;
    }
  return o;
}

void check_inputs(const Grid2& surface, const Hyperbolic3dOptions& o) {
  validate(surface, "surface");
  require(surface.dim == 3, "hyperbolic_3d needs a surface patch with 3 coordinates per point");
  const bool periodic[2] = {o.periodic_i, o.periodic_j};
  const std::size_t n[2] = {surface.ni, surface.nj};
  const PatchEdge edges[2][2] = {{o.i_min, o.i_max}, {o.j_min, o.j_max}};
  for (int d = 0; d < 2; ++d) {
    const char* name = d ? "j" : "i";
    // Edge points step with their inner neighbour, so an open direction needs an interior point.
    require(n[d] >= 3, std::string("hyperbolic_3d needs at least 3 surface points in ") + name + ", got " +
                           std::to_string(n[d]));
    if (periodic[d]) {
      require(edges[d][0] == PatchEdge::Free && edges[d][1] == PatchEdge::Free,
              std::string("the surface is periodic in ") + name + ": its " + name +
                  " edges cannot have plane or pole conditions");
    }
    for (int side = 0; side < 2; ++side)
      if (edges[d][side] == PatchEdge::Pole)
        require(periodic[1 - d], std::string("edge ") + edge_name(side, name) + " is a pole: the surface must be " +
                                     "periodic in " + (d ? "i" : "j") + ", around the pole");
    // A pole's normal and its smooth continuation come from two rings, neither of them a pole.
    const int poles = int(edges[d][0] == PatchEdge::Pole) + int(edges[d][1] == PatchEdge::Pole);
    require(poles == 0 || n[d] >= std::size_t(2 * poles + 1),
            std::string("a pole needs two rings of points beside it: ") + std::to_string(n[d]) + " points in " +
                name + " with " + std::to_string(poles) + " pole(s), at least " + std::to_string(2 * poles + 1));
  }
  // Symmetry edges must lie on their plane (to a tolerance relative to the patch size).
  const double size = patch_size(surface);
  require(size > 0, "the surface patch is a single point");
  for (int d = 0; d < 2; ++d)
    for (int side = 0; side < 2; ++side) {
      if (edges[d][side] != PatchEdge::Pole) continue;
      const std::size_t apart = first_apart(surface, d, side ? n[d] - 1 : 0, size);
      require(apart == 0, std::string("edge ") + edge_name(side, d ? "j" : "i") + " is a pole, but its points do " +
                              "not coincide (point " + std::to_string(apart) + ")");
    }
  // A pole's own points coincide by definition; its pairs are left out of the checks below.
  auto on_pole = [&](int d, std::size_t a) {
    return (a == 0 && edges[d][0] == PatchEdge::Pole) || (a + 1 == n[d] && edges[d][1] == PatchEdge::Pole);
  };
  for (int d = 0; d < 2; ++d)
    for (int side = 0; side < 2; ++side) {
      const int axis = plane_axis(edges[d][side]);
      if (axis < 0) continue;
      const std::size_t a = side ? n[d] - 1 : 0, count = n[1 - d];
      auto coord = [&](std::size_t b) { return (d == 0 ? surface.at(a, b) : surface.at(b, a))[axis]; };
      for (std::size_t b = 0; b < count; ++b)
        require(std::abs(coord(b) - coord(0)) <= 1e-9 * size,
                std::string("edge ") + edge_name(side, d ? "j" : "i") + " is to stay on a plane " +
                    "xyz"[axis] + " = const, but its points are not on one (point " + std::to_string(b) + ")");
    }
  const std::string collapsed =
      "only a whole edge collapsed to one point across a periodic direction can be marched: a pole)";
  auto point_name = [](std::size_t i, std::size_t j) {
    return "(" + std::to_string(i) + ", " + std::to_string(j) + ")";
  };
  for (std::size_t i = 0; i < surface.ni; ++i)
    for (std::size_t j = 0; j < surface.nj; ++j) {
      // Coincident to round-off: a pole computed with cos(90 deg) = 6e-17 is still a pole.
      require(i + 1 == surface.ni || on_pole(1, j) ||
                  distance(surface.at(i, j), surface.at(i + 1, j), 3) > 1e-12 * size,
              "surface points " + point_name(i, j) + " and " + point_name(i + 1, j) + " coincide (" + collapsed);
      require(j + 1 == surface.nj || on_pole(0, i) ||
                  distance(surface.at(i, j), surface.at(i, j + 1), 3) > 1e-12 * size,
              "surface points " + point_name(i, j) + " and " + point_name(i, j + 1) + " coincide (" + collapsed);
    }
  if (o.periodic_i)
    for (std::size_t j = 0; j < surface.nj; ++j)
      require(on_pole(1, j) || distance(surface.at(0, j), surface.at(surface.ni - 1, j), 3) > 0,
              "a surface periodic in i must not repeat its first i-line at the end");
  if (o.periodic_j)
    for (std::size_t i = 0; i < surface.ni; ++i)
      require(on_pole(0, i) || distance(surface.at(i, 0), surface.at(i, surface.nj - 1), 3) > 0,
              "a surface periodic in j must not repeat its first j-line at the end");
  require(!o.distances.empty(), "hyperbolic_3d needs at least one layer distance");
  require_finite(o.distances.data(), o.distances.size(), "layer distances");
  require(o.distances[0] > 0, "the first layer distance (first-cell height) must be positive");
  for (std::size_t l = 1; l < o.distances.size(); ++l)
    require(o.distances[l] > o.distances[l - 1],
            "layer distances must increase strictly; distance " + std::to_string(l) + " is not above distance " +
                std::to_string(l - 1));
  require(std::isfinite(o.dissipation) && o.dissipation >= 0, "dissipation must be >= 0");
  require(o.volume_smoothing >= 0, "volume_smoothing must be >= 0");
}

// Solves one line of the factored system (I + C d - e D2) x = rhs along direction d, the unknowns
// and right-hand sides being `x` in line order. Edge rows follow the patch's edge conditions:
// a symmetry edge folds the mirrored neighbour into the inner one, a free edge copies its neighbour,
// a pole keeps its right-hand side (its own step).
void solve_line(const Direction& dir, const std::vector<M3>& C, const std::vector<double>& ei, std::vector<V3>& x,
                std::vector<M3>& L, std::vector<M3>& D, std::vector<M3>& U) {
  const std::size_t n = dir.n;
  for (std::size_t a = 0; a < n; ++a) {
    L[a] = (-0.5) * C[a] - M3::identity(ei[a]);
    D[a] = M3::identity(1.0 + 2.0 * ei[a]);
    U[a] = 0.5 * C[a] - M3::identity(ei[a]);
  }
  if (dir.periodic) {
    internal::solve_cyclic_block_tridiagonal(L, D, U, x);
    return;
  }
  if (dir.lo == PatchEdge::Pole) {
    D[0] = M3::identity(), U[0] = M3{};  // x[0] is the pole's own step
  } else if (dir.lo == PatchEdge::Free) {
    D[0] = M3::identity();
    U[0] = M3::identity(-1.0);
    x[0] = {};
  } else {
    U[0] = U[0] + L[0] * mirror_matrix(plane_axis(dir.lo));
  }
  if (dir.hi == PatchEdge::Pole) {
    D[n - 1] = M3::identity(), L[n - 1] = M3{};
  } else if (dir.hi == PatchEdge::Free) {
    D[n - 1] = M3::identity();
    L[n - 1] = M3::identity(-1.0);
    x[n - 1] = {};
  } else {
    L[n - 1] = L[n - 1] + U[n - 1] * mirror_matrix(plane_axis(dir.hi));
  }
  internal::solve_block_tridiagonal(L, D, U, x);
}

}  // namespace

Grid3 hyperbolic_3d(const Grid2& surface, const Hyperbolic3dOptions& given) {
  const Hyperbolic3dOptions options = with_poles(surface, given);
  check_inputs(surface, options);
  const Patch patch({surface.ni, options.periodic_i, options.i_min, options.i_max},
                    {surface.nj, options.periodic_j, options.j_min, options.j_max});
  const std::size_t ni = surface.ni, nj = surface.nj, count = ni * nj, layers = options.distances.size() + 1;
  std::vector<V3> r(count), next(count);
  for (std::size_t i = 0; i < ni; ++i)
    for (std::size_t j = 0; j < nj; ++j) {
      const double* p = surface.at(i, j);
      r[patch.index(i, j)] = {p[0], p[1], p[2]};
    }

  Grid3 grid(options.periodic_i ? ni + 1 : ni, options.periodic_j ? nj + 1 : nj, layers);
  auto store = [&](std::size_t l) {
    for (std::size_t i = 0; i < grid.ni; ++i)
      for (std::size_t j = 0; j < grid.nj; ++j) {
        const V3 p = r[patch.index(i % ni, j % nj)];
        double* q = grid.at(i, j, l);
        q[0] = p.x, q[1] = p.y, q[2] = p.z;
      }
  };
  store(0);

  // Per point: tangents, normal n = r_xi x r_eta (|n| is the area element), local step s.
  std::vector<V3> txi(count), teta(count), normal(count), step(count), rhs(count);
  std::vector<double> area(count), volume(count), smoothed(count);
  // As in 2-D: distance marched so far, the gain that makes the smoothed step reach the requested
  // distance, and the spans along each direction that feed the grid-convergence sensor. Unlike 2-D,
  // points ahead of their layer's distance are slowed down too: a surface's concave regions (a
  // torus' inner side) run ahead otherwise, and no 3-D case has shown lines bunching from it.
  std::vector<double> marched(count, 0.0), gain(count, 1.0), asked(count);
  std::vector<double> span_xi(count), span_eta(count), span_xi_before(count), span_eta_before(count);
  std::vector<double> ei_xi(count), ei_eta(count);
  std::vector<M3> c_xi(count), c_eta(count);

  // Poles: the collapsed line's points, those of its ring (the next line in) and of the line after.
  struct Pole {
    std::vector<std::size_t> row, ring, beyond;
  };
  std::vector<Pole> poles;
  std::vector<char> on_pole(count, 0);
  const PatchEdge edges[2][2] = {{options.i_min, options.i_max}, {options.j_min, options.j_max}};
  for (int d = 0; d < 2; ++d)
    for (int side = 0; side < 2; ++side) {
      if (edges[d][side] != PatchEdge::Pole) continue;
      const std::size_t n = patch.direction(d).n;
      const std::size_t line[3] = {side ? n - 1 : 0, side ? n - 2 : 1, side ? n - 3 : 2};
      Pole pole;
      for (std::size_t b = 0; b < patch.direction(1 - d).n; ++b) {
        std::size_t at[3];
        for (int c = 0; c < 3; ++c) at[c] = d == 0 ? patch.index(line[c], b) : patch.index(b, line[c]);
        pole.row.push_back(at[0]), pole.ring.push_back(at[1]), pole.beyond.push_back(at[2]);
        on_pole[at[0]] = 1;
      }
      poles.push_back(std::move(pole));
    }

  auto tangents = [&](std::size_t layer) {
    for (std::size_t i = 0; i < ni; ++i)
      for (std::size_t j = 0; j < nj; ++j) {
        const std::size_t k = patch.index(i, j);
        const Neighbours a = patch.neighbours(r, i, j, 0), b = patch.neighbours(r, i, j, 1);
        txi[k] = a.tangent;
        teta[k] = b.tangent;
        normal[k] = internal::cross(txi[k], teta[k]);
        area[k] = internal::norm(normal[k]);
        span_xi[k] = internal::norm(a.after - r[k]) + internal::norm(r[k] - a.before);
        span_eta[k] = internal::norm(b.after - r[k]) + internal::norm(r[k] - b.before);
      }
    // A pole's normal: its ring's normals summed (area-weighted, they all lean away from the
    // axis), with the ring's mean area element so that its cell volumes match the ring's.
    for (const Pole& pole : poles) {
      V3 sum;
      double mean_area = 0;
      for (std::size_t k : pole.ring) sum = sum + normal[k], mean_area += area[k];
      mean_area /= double(pole.ring.size());
      const double length = internal::norm(sum);
      if (!(length > 1e-9 * mean_area * double(pole.ring.size()))) {
        const std::string what = "the ring around a pole has no mean normal (its normals cancel)";
        if (layer == 0) throw InputError(what + ": the surface around the pole is not a cap");
        throw MeshingError(what + " at layer " + std::to_string(layer) + ": use more surface points around and "
                           "beside the pole, or march a smaller distance");
      }
      for (std::size_t k : pole.row) normal[k] = (mean_area / length) * sum, area[k] = mean_area;
    }
  };
  tangents(0);
  for (std::size_t i = 0; i < ni; ++i)
    for (std::size_t j = 0; j < nj; ++j) {
      const std::size_t k = patch.index(i, j);
      if (on_pole[k]) continue;
      const double lx = internal::norm(txi[k]), le = internal::norm(teta[k]);
      require(lx > 0 && le > 0 && area[k] > 1e-9 * lx * le,
              "the surface is degenerate at point (" + std::to_string(i) + ", " + std::to_string(j) +
                  "): its i and j tangents are zero or parallel (only an edge collapsed to one point across a "
                  "periodic direction can be marched, as a pole)");
    }

  // Neighbour averaging over the four neighbours (mirror images at symmetry edges, the point
  // itself past free edges); the neighbour indices are fixed, so they are tabulated once.
  std::vector<std::array<std::size_t, 4>> around(count);
  for (std::size_t i = 0; i < ni; ++i)
    for (std::size_t j = 0; j < nj; ++j)
      around[patch.index(i, j)] = {patch.step(i, j, 0, -1), patch.step(i, j, 0, 1), patch.step(i, j, 1, -1),
                                   patch.step(i, j, 1, 1)};
  auto average = [&](std::vector<double>& f, double weight) {
    // A pole's entries extrapolated linearly along each line through it: areas (and so cell
    // volumes) fall to zero toward a pole, and averaging the ring with the pole's own value would
    // drive the ring ahead (by 16 % of the distance marched on a sphere).
    for (const Pole& pole : poles)
      for (std::size_t b = 0; b < pole.row.size(); ++b)
        f[pole.row[b]] = std::max(0.0, 2 * f[pole.ring[b]] - f[pole.beyond[b]]);
    for (std::size_t k = 0; k < count; ++k) {
      const auto& n = around[k];
      smoothed[k] = (1 - weight) * f[k] + 0.25 * weight * (f[n[0]] + f[n[1]] + f[n[2]] + f[n[3]]);
    }
    f.swap(smoothed);
  };

  Progress progress(options.progress, "hyperbolic marching", layers - 1);
  const ProgressCallback no_progress;  // the parallel sweeps report nothing; layers do

  for (std::size_t l = 0; l + 1 < layers; ++l) {
    if (l > 0) tangents(l);
    const double target = options.distances[l];
    const double ds = target - (l ? options.distances[l - 1] : 0.0);
    // Chan & Steger's layer scaling: no smoothing on the first layer, growing outward.
    const double fraction = double(l) / double(std::max<std::size_t>(layers - 2, 1));
    const double growth = std::sqrt(fraction);
    for (std::size_t k = 0; k < count; ++k)
      volume[k] = gain[k] * std::clamp(target - marched[k], 0.8 * ds, 1.25 * ds) * area[k];
    // Volume smoothing keeps lines from converging over concave regions; zero weight at the wall.
    for (int pass = 0; fraction > 0 && pass < options.volume_smoothing; ++pass) average(volume, 0.5 * fraction);

    for (std::size_t i = 0; i < ni; ++i)
      for (std::size_t j = 0; j < nj; ++j) {
        const std::size_t k = patch.index(i, j);
        if (on_pole[k]) {
          // Straight along its normal by the requested distance, unsmoothed: a fixed end for
          // the sweeps (all of its points step alike, so it stays one point).
          step[k] = rhs[k] = (std::clamp(target - marched[k], 0.8 * ds, 1.25 * ds) / area[k]) * normal[k];
          asked[k] = internal::norm(step[k]);
          c_xi[k] = c_eta[k] = M3{};
          ei_xi[k] = ei_eta[k] = 0.0;
          continue;
        }
        const V3 n = normal[k], a = txi[k], b = teta[k];
        const double n2 = area[k] * area[k];
        const V3 s = (volume[k] / n2) * n;  // orthogonal to both tangents, volume-consistent
        step[k] = s;
        asked[k] = volume[k] / (area[k] * gain[k]);
        // C^-1 has the columns (b x n, n x a, n) / |n|^2 for C = rows (a, b, a x b).
        const M3 Cinv = (1.0 / n2) * M3::columns(internal::cross(b, n), internal::cross(n, a), n);
        const M3 A = M3::rows(s, V3{}, internal::cross(b, s));
        const M3 B = M3::rows(V3{}, s, internal::cross(s, a));
        c_xi[k] = Cinv * A;
        c_eta[k] = Cinv * B;
        // Dissipation per direction: eps_c x layer scaling x step-to-spacing ratio x sensor.
        const Neighbours na = patch.neighbours(r, i, j, 0), nb = patch.neighbours(r, i, j, 1);
        auto coefficient = [&](double spacing, double before, double now) {
          const double sensor = l > 0 ? std::clamp(std::pow(before / now, 2.0 / growth), 0.1, 100.0) : 1.0;
          return options.dissipation * growth * (internal::norm(s) / spacing) * sensor;
        };
        const double ee_xi = coefficient(internal::norm(a), span_xi_before[k], span_xi[k]);
        const double ee_eta = coefficient(internal::norm(b), span_eta_before[k], span_eta[k]);
        // Implicit = 2 x explicit: unconditionally damped, as in 2-D. No smoothing across a free
        // edge (there is no second difference there).
        ei_xi[k] = na.one_sided ? 0.0 : 2.0 * ee_xi;
        ei_eta[k] = nb.one_sided ? 0.0 : 2.0 * ee_eta;
        V3 f = s;
        if (!na.one_sided) f = f + ee_xi * (na.after - 2.0 * r[k] + na.before);
        if (!nb.one_sided) f = f + ee_eta * (nb.after - 2.0 * r[k] + nb.before);
        rhs[k] = f;
      }
    span_xi_before.swap(span_xi);
    span_eta_before.swap(span_eta);

    // Approximate factorization: (I + C_xi d_xi - e D2_xi) then (I + C_eta d_eta - e D2_eta).
    // The lines of each sweep are independent: solved in parallel, each in its own work arrays.
    const Direction& di = patch.direction(0);
    const Direction& dj = patch.direction(1);
    auto sweep = [&](int d, const std::vector<M3>& c, const std::vector<double>& e) {
      const Direction& dir = patch.direction(d);
      const std::size_t lines = d == 0 ? nj : ni;
      Progress quiet(no_progress, "", lines);
      internal::parallel_for(lines, [&](std::size_t b) {
        std::vector<M3> cl(dir.n), L(dir.n), D(dir.n), U(dir.n);
        std::vector<double> el(dir.n);
        std::vector<V3> x(dir.n);
        auto at = [&](std::size_t a) { return d == 0 ? patch.index(a, b) : patch.index(b, a); };
        for (std::size_t a = 0; a < dir.n; ++a) cl[a] = c[at(a)], el[a] = e[at(a)], x[a] = rhs[at(a)];
        solve_line(dir, cl, el, x, L, D, U);
        for (std::size_t a = 0; a < dir.n; ++a) rhs[at(a)] = x[a];
      }, quiet);
    };
    // The first layer is the local solution itself: exactly orthogonal and exactly the requested
    // height (no smoothing there either). The coupling would tilt it at corners such as a blunt
    // trailing edge's base, by 1.5 degrees on the wing example.
    if (l > 0) {
      sweep(0, c_xi, ei_xi);
      sweep(1, c_eta, ei_eta);
    }

    // Edge conditions on the final step: a symmetry point stays exactly on its plane; a free edge
    // point steps as far as its inner neighbour (j edges first, then i edges, so that corners take
    // their i-neighbour's corrected step).
    auto fix_edge = [&](std::size_t i, std::size_t j, std::size_t inner, PatchEdge edge) {
      if (edge == PatchEdge::Pole) return;
      const std::size_t k = patch.index(i, j);
      const int axis = plane_axis(edge);
      if (axis >= 0) {
        set_component(rhs[k], axis, 0.0);
      } else {
        // Along its own normal at the wall (orthogonal there); parallel to the inner line toward
        // the outer layers, where the own normal of a strongly curved edge (a wing tip near the
        // trailing edge) would cross the inner line.
        const V3 own = (internal::norm(rhs[inner]) / internal::norm(step[k])) * step[k];
        rhs[k] = (1 - fraction) * own + fraction * rhs[inner];
      }
    };
    if (!dj.periodic)
      for (std::size_t i = 0; i < ni; ++i) {
        fix_edge(i, 0, patch.index(i, std::min<std::size_t>(1, nj - 1)), dj.lo);
        fix_edge(i, nj - 1, patch.index(i, nj - 2), dj.hi);
      }
    if (!di.periodic)
      for (std::size_t j = 0; j < nj; ++j) {
        fix_edge(0, j, patch.index(1, j), di.lo);
        fix_edge(ni - 1, j, patch.index(ni - 2, j), di.hi);
      }

    for (std::size_t k = 0; k < count; ++k) {
      require(std::isfinite(rhs[k].x) && std::isfinite(rhs[k].y) && std::isfinite(rhs[k].z),
              "hyperbolic marching diverged at layer " + std::to_string(l + 1));
      const double h = internal::dot(rhs[k], normal[k]) / area[k];  // normal distance of the step
      if (h > 0) gain[k] = std::clamp(gain[k] * asked[k] / h, 0.8, 1.5);
      // The first layer is the requested first-cell height exactly.
      const double scale = l == 0 && h > 0 ? std::clamp(ds / h, 0.8, 1.25) : 1.0;
      rhs[k] = scale * rhs[k];
      marched[k] += scale * h;
      next[k] = r[k] + rhs[k];
    }
    // A pole's straight step keeps it at exactly the layer's distance; but the ring around a sharp
    // tip (an ogive's nose) fans out sideways and lags the axis, so further out the straight pole
    // leaves a spike in the layer (the outer layer met the axis at 39 degrees instead of 90). Where
    // the layer's own smooth continuation onto the axis, the paraboloid z = z0 - k rho^2 / 2
    // through its ring and the next ring, lies behind the straight step, the pole falls back
    // toward it, weighted by the layer fraction squared (none near the wall).
    for (const Pole& pole : poles) {
      const std::size_t k0 = pole.row[0];
      const V3 axis = (1.0 / area[k0]) * normal[k0], straight = next[k0];
      auto cylindrical = [&](const std::vector<std::size_t>& line, double& z, double& rho) {
        z = rho = 0;
        for (std::size_t k : line) {
          const V3 v = next[k] - straight;
          const double along = internal::dot(v, axis);
          z += along, rho += internal::norm(v - along * axis);
        }
        z /= double(line.size()), rho /= double(line.size());
      };
      double z1, rho1, z2, rho2;
      cylindrical(pole.ring, z1, rho1);
      cylindrical(pole.beyond, z2, rho2);
      if (!(rho2 > rho1 && rho1 > 0)) continue;
      const double bend = 2 * (z1 - z2) / (rho2 * rho2 - rho1 * rho1);
      // Only ever back from the straight step (the paraboloid through two coarse rings far off the
      // axis overshoots it: 5 times the layer distance on a 5-point meridian), never behind the
      // ring, never less than half a step ahead of the last layer.
      const double fit = std::min(std::max(z1 + 0.5 * bend * rho1 * rho1, z1), 0.0);
      const double shift = std::max(fraction * fraction * fit, 0.5 * ds - internal::dot(rhs[k0], axis));
      const V3 moved = straight + shift * axis;
      for (std::size_t k : pole.row) {
        marched[k] += internal::dot(moved - next[k], axis);
        next[k] = moved;
      }
    }
    // The gain is a trend over the layer, not a per-line correction (see hyperbolic.cpp).
    for (int pass = 0; pass < 4; ++pass) average(gain, 0.5);

    // A hexahedron of the new layer whose centre Jacobian is not positive is a fold (quality.hpp's
    // definition): report where, never return it. Corner Jacobians are not the test: at a sharp
    // trailing edge the wall corners are nearly flat by geometry, not folded.
    const std::size_t ci = di.periodic ? ni : ni - 1, cj = dj.periodic ? nj : nj - 1;
    for (std::size_t i = 0; i < ci; ++i)
      for (std::size_t j = 0; j < cj; ++j) {
        const std::size_t i1 = (i + 1) % ni, j1 = (j + 1) % nj;
        const std::size_t id[2][2] = {{patch.index(i, j), patch.index(i, j1)}, {patch.index(i1, j), patch.index(i1, j1)}};
        auto p = [&](int a, int b, int c) { return c ? next[id[a][b]] : r[id[a][b]]; };
        V3 ei, ej, ek;
        for (int a = 0; a < 2; ++a)
          for (int b = 0; b < 2; ++b) {
            ei = ei + (p(1, a, b) - p(0, a, b));
            ej = ej + (p(a, 1, b) - p(a, 0, b));
            ek = ek + (p(a, b, 1) - p(a, b, 0));
          }
        const double jacobian = internal::dot(internal::cross(ei, ej), ek);
        if (!(jacobian > 0)) {
          const V3 q = r[id[0][0]];
          std::ostringstream msg;
          msg << "hyperbolic marching folds at layer " << l + 1 << " in the cell at surface point (" << i << ", " << j
              << ") near (" << q.x << ", " << q.y << ", " << q.z << "): increase the smoothing (dissipation), "
              << "use more surface points, or march a smaller distance";
          throw MeshingError(msg.str());
        }
      }
    r.swap(next);
    store(l + 1);
    progress.update(l + 1);
  }
  progress.finish();
  return grid;
}

}  // namespace meshloom::structured
