#pragma once
// Internal to elliptic_3d (meshloom/structured/elliptic_3d.hpp): the state its parts share.
//   setup.cpp                the options, the face lists and the initial grid; the unknowns; the
//                            interior control functions
//   boundary_conditions.cpp  sliding faces and sliding edges
//   wall_control.cpp         wall modes and held slabs, wall points, the Hilgenstock-White
//                            corrections and their response
//   linear_solve.cpp         the frozen-coefficient operator: BiCGSTAB with a box multigrid
//   driver.cpp               elliptic_3d(): the accelerated fixed-point iteration and its result
#include <Eigen/Dense>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "meshloom/structured/elliptic_3d.hpp"
#include "structured/elliptic_3d/edge_curve.hpp"
#include "structured/elliptic_3d/face_surface.hpp"

namespace meshloom::structured::internal::elliptic3d {

using Vec3 = std::array<double, 3>;
inline Vec3 sub(const Vec3& a, const Vec3& b) { return {a[0] - b[0], a[1] - b[1], a[2] - b[2]}; }
inline Vec3 cross(const Vec3& a, const Vec3& b) {
  return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}
inline double dot(const Vec3& a, const Vec3& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }

// Offsets of the 27-point neighbourhood, index (di + 1) * 9 + (dj + 1) * 3 + (dk + 1).
constexpr int offset(int di, int dj, int dk) { return (di + 1) * 9 + (dj + 1) * 3 + (dk + 1); }
constexpr int kCentre = offset(0, 0, 0);
inline int face(int d, int s) { return offset(d == 0 ? s : 0, d == 1 ? s : 0, d == 2 ? s : 0); }
inline int edge(int d, int sd, int e, int se) {
  int o[3] = {0, 0, 0};
  o[d] = sd;
  o[e] = se;
  return offset(o[0], o[1], o[2]);
}

struct Solver {
  std::array<std::size_t, 3> n{}, first{}, m{};  // points, first unknown index, unknowns per direction
  std::array<bool, 3> periodic{};
  std::vector<Vec3> p;     // grid points, flat (i * n1 + j) * n2 + k
  std::vector<Vec3> ctl;   // P, Q, R per point
  std::vector<long> unknown;  // per flat index of a master point: its unknown number, or -1
  double collapsed = 0;       // an edge this short is collapsed (a pole's line): its corners are not tested

  std::size_t at(std::size_t i, std::size_t j, std::size_t k) const { return (i * n[1] + j) * n[2] + k; }
  // The one stored copy of a point: a periodic direction's last plane is its first.
  std::size_t master(std::array<long, 3> c) const {
    for (std::size_t d = 0; d < 3; ++d)
      if (periodic[d]) {
        const long period = long(n[d] - 1);
        c[d] = ((c[d] % period) + period) % period;
      }
    return at(std::size_t(c[0]), std::size_t(c[1]), std::size_t(c[2]));
  }
  void sync_copies() {
    for (std::size_t i = 0; i < n[0]; ++i)
      for (std::size_t j = 0; j < n[1]; ++j)
        for (std::size_t k = 0; k < n[2]; ++k) {
          const std::size_t q = at(i, j, k), c = master({long(i), long(j), long(k)});
          if (q != c) p[q] = p[c];
        }
  }

  using Stencil = std::array<std::uint32_t, 27>;
  Stencil stencil(std::size_t i, std::size_t j, std::size_t k) const {
    Stencil s{};
    for (int di = -1; di <= 1; ++di)
      for (int dj = -1; dj <= 1; ++dj)
        for (int dk = -1; dk <= 1; ++dk)
          s[std::size_t(offset(di, dj, dk))] =
              std::uint32_t(master({long(i) + di, long(j) + dj, long(k) + dk}));
    return s;
  }
  // The stencil of flat point q.
  Stencil stencil(std::size_t q) const { return stencil(q / (n[1] * n[2]), (q / n[2]) % n[1], q % n[2]); }

  struct Metrics {
    Vec3 rd[3], a[3];  // first derivatives and cofactor vectors
    double G[3][3];
  };
  Metrics metrics(const Stencil& s) const {
    Metrics M;
    for (int d = 0; d < 3; ++d) {
      const Vec3 v = sub(p[s[std::size_t(face(d, 1))]], p[s[std::size_t(face(d, -1))]]);
      M.rd[d] = {0.5 * v[0], 0.5 * v[1], 0.5 * v[2]};
    }
    M.a[0] = cross(M.rd[1], M.rd[2]);
    M.a[1] = cross(M.rd[2], M.rd[0]);
    M.a[2] = cross(M.rd[0], M.rd[1]);
    for (int d = 0; d < 3; ++d)
      for (int e = 0; e < 3; ++e) M.G[d][e] = dot(M.a[d], M.a[e]);
    return M;
  }
  // The second-derivative part sum_ij G_ij r_{ij} of the equations (a vector).
  Vec3 second_part(const Stencil& s, const Metrics& M) const {
    Vec3 L{0, 0, 0};
    const Vec3& c = p[s[kCentre]];
    for (int d = 0; d < 3; ++d) {
      const Vec3& a = p[s[std::size_t(face(d, 1))]];
      const Vec3& b = p[s[std::size_t(face(d, -1))]];
      for (int x = 0; x < 3; ++x) L[std::size_t(x)] += M.G[d][d] * (a[std::size_t(x)] - 2 * c[std::size_t(x)] + b[std::size_t(x)]);
      for (int e = d + 1; e < 3; ++e) {
        const Vec3& pp = p[s[std::size_t(edge(d, 1, e, 1))]];
        const Vec3& mm = p[s[std::size_t(edge(d, -1, e, -1))]];
        const Vec3& pm = p[s[std::size_t(edge(d, 1, e, -1))]];
        const Vec3& mp = p[s[std::size_t(edge(d, -1, e, 1))]];
        for (int x = 0; x < 3; ++x)
          L[std::size_t(x)] += 0.5 * M.G[d][e] * (pp[std::size_t(x)] + mm[std::size_t(x)] - pm[std::size_t(x)] - mp[std::size_t(x)]);
      }
    }
    return L;
  }

  // The frozen-coefficient equation of a point divided by 2 (G00 + G11 + G22), so that the
  // centre coefficient is -1: weights of the +d and -d neighbours and of the cross terms
  // (+d+e and -d-e get `cross`, +d-e and -d+e get -`cross`).
  struct Row {
    double plus[3], minus[3], cross[3];  // cross: (0,1), (0,2), (1,2)
    double scale;                        // the smallest of the three spacings
  };
  Row row(const Stencil& s, const Vec3& control) const {
    const Metrics M = metrics(s);
    const double D = 2 * (M.G[0][0] + M.G[1][1] + M.G[2][2]);
    Row r;
    for (int d = 0; d < 3; ++d) {
      r.plus[d] = M.G[d][d] * (1 + 0.5 * control[std::size_t(d)]) / D;
      r.minus[d] = M.G[d][d] * (1 - 0.5 * control[std::size_t(d)]) / D;
    }
    r.cross[0] = 0.5 * M.G[0][1] / D;
    r.cross[1] = 0.5 * M.G[0][2] / D;
    r.cross[2] = 0.5 * M.G[1][2] / D;
    r.scale = std::sqrt(std::min({dot(M.rd[0], M.rd[0]), dot(M.rd[1], M.rd[1]), dot(M.rd[2], M.rd[2])}));
    return r;
  }
  // (weight, neighbour offset) pairs of a row, the centre excluded.
  template <class F>
  static void for_each_weight(const Row& r, F&& f) {
    for (int d = 0; d < 3; ++d) {
      f(r.plus[d], face(d, 1));
      f(r.minus[d], face(d, -1));
    }
    const int pairs[3][2] = {{0, 1}, {0, 2}, {1, 2}};
    for (int c = 0; c < 3; ++c) {
      const int d = pairs[c][0], e = pairs[c][1];
      f(r.cross[c], edge(d, 1, e, 1));
      f(r.cross[c], edge(d, -1, e, -1));
      f(-r.cross[c], edge(d, 1, e, -1));
      f(-r.cross[c], edge(d, -1, e, 1));
    }
  }
  Vec3 apply(const Row& r, const Stencil& s) const {
    Vec3 v = p[s[kCentre]];
    v = {-v[0], -v[1], -v[2]};
    for_each_weight(r, [&](double w, int o) {
      const Vec3& q = p[s[std::size_t(o)]];
      v[0] += w * q[0];
      v[1] += w * q[1];
      v[2] += w * q[2];
    });
    return v;
  }
  // The control functions that make the grid an exact solution at this point:
  // sum_d G_dd P_d r_d = -L, and r_d . a_e = J delta_de gives P_e = -(L . a_e) / (J G_ee).
  Vec3 inverse_control(const Stencil& s) const {
    const Metrics M = metrics(s);
    const Vec3 L = second_part(s, M);
    const double J = dot(M.rd[0], M.a[0]);
    Vec3 c;
    for (int d = 0; d < 3; ++d) c[std::size_t(d)] = -dot(L, M.a[d]) / (J * M.G[d][d]);
    return c;
  }

  // Corner Jacobians of cell (i, j, k): the triple product of its three edges at each corner,
  // signed so that all eight are positive for a right-handed cell, negative for a left-handed one.
  // Returns the smallest and the largest. A corner on a collapsed edge (a pole's cells, marched by
  // hyperbolic_3d: boundary points that coincide) is zero by construction, not folded, and left out.
  std::pair<double, double> corner_jacobians(std::size_t i, std::size_t j, std::size_t k) const {
    double lo = 1e300, hi = -1e300;
    for (int c = 0; c < 8; ++c) {
      const int b[3] = {c & 1, (c >> 1) & 1, (c >> 2) & 1};
      const Vec3& o = p[at(i + std::size_t(b[0]), j + std::size_t(b[1]), k + std::size_t(b[2]))];
      Vec3 e[3];
      double sign = 1;
      for (int d = 0; d < 3; ++d) {
        int f[3] = {b[0], b[1], b[2]};
        f[d] = 1 - f[d];
        e[d] = sub(p[at(i + std::size_t(f[0]), j + std::size_t(f[1]), k + std::size_t(f[2]))], o);
        if (b[d]) sign = -sign;
      }
      if (std::min({dot(e[0], e[0]), dot(e[1], e[1]), dot(e[2], e[2])}) <= collapsed * collapsed) continue;
      const double jac = sign * dot(e[0], cross(e[1], e[2]));
      lo = std::min(lo, jac);
      hi = std::max(hi, jac);
    }
    return {lo, hi};
  }
  double orientation() const {
    double sum = 0;
    for (std::size_t i = 0; i + 1 < n[0]; ++i)
      for (std::size_t j = 0; j + 1 < n[1]; ++j)
        for (std::size_t k = 0; k + 1 < n[2]; ++k) {
          const Vec3& a = p[at(i, j, k)];
          sum += dot(sub(p[at(i + 1, j, k)], a), cross(sub(p[at(i, j + 1, k)], a), sub(p[at(i, j, k + 1)], a)));
        }
    return sum >= 0 ? 1 : -1;
  }
  // The first cell with a corner Jacobian that does not have the orientation's sign, or false.
  bool folded(double sign, std::array<std::size_t, 3>& cell) const {
    for (std::size_t i = 0; i + 1 < n[0]; ++i)
      for (std::size_t j = 0; j + 1 < n[1]; ++j)
        for (std::size_t k = 0; k + 1 < n[2]; ++k) {
          const auto [lo, hi] = corner_jacobians(i, j, k);
          if (!(sign > 0 ? lo > 0 : hi < 0)) {
            cell = {i, j, k};
            return true;
          }
        }
    return false;
  }
};

inline std::string cell_text(const std::array<std::size_t, 3>& c) {
  return "(" + std::to_string(c[0]) + ", " + std::to_string(c[1]) + ", " + std::to_string(c[2]) + ")";
}
inline bool known_mode(Elliptic3dWallMode w) {
  return w == Elliptic3dWallMode::HilgenstockWhite || w == Elliptic3dWallMode::Hold;
}
extern const char* const axis_names[3];  // "i", "j", "k"
extern const char* const face_names[6];  // "imin", "imax", "jmin", "jmax", "kmin", "kmax"

// Wall points: per face its master points off the face's edges, each with the line of points
// going off the wall, the wall normal on the grid's side and the requested height.
struct WallPoint {
  std::size_t c, d;  // the wall point; its line runs along index direction d
  long step;         // flat-index step of the line away from the wall
  Vec3 normal;       // unit wall normal, into the grid
  double height;     // requested first-point height
  Eigen::Matrix3d K, K_inv;  // first-point displacement per unit correction of P, Q, R
  std::vector<Vec3> reach;   // per index l off the wall: decay times the tangential scaling
  std::size_t free = 0;      // points l = 1..free of the line are unknowns (it ends at a held slab or the far face)
  bool held = false;         // on a held wall: only measured
};

// A point of a sliding face: its face coordinates (u, v), its interior neighbour and the face
// spacings that turn (u, v) into displacement units for the accelerated state.
struct Slider {
  std::size_t c, inner, surface;
  double u, v;    // current face coordinates (unwrapped in a periodic direction)
  double hu, hv;  // initial face spacings along u and v
  double u_min, u_max, v_min, v_max;  // the face (unbounded in a periodic direction)
};

// A point of a sliding edge: its edge coordinate t, the neighbour whose perpendicular foot it
// moves to and the edge spacing (displacement units for the state).
struct EdgeSlider {
  std::size_t c, inner, curve;
  double t, h, t_min, t_max;
};

// What the iteration works on, fixed before its first step except for the points' positions, the
// control functions and the sliders' coordinates.
struct Problem {
  Solver S;
  std::size_t N = 0;  // points
  std::vector<BlockFace> walls, sliding;  // sorted and checked
  // Wall modes and held slabs (wall_control.cpp): per direction the layers held off its min and
  // max faces; the unknowns are the interior box less them (first index and count per direction).
  std::array<bool, 6> held_face{};
  bool all_held = false;
  std::array<std::size_t, 3> held_lo{}, held_hi{}, box_first{}, box_m{};
  double sign = 0;  // orientation of the cells: +1 or -1
  std::vector<std::size_t> points;  // flat index of each unknown
  std::vector<Solver::Stencil> stencils;
  std::vector<Vec3> ctl_exact;  // the interior control before smoothing
  std::vector<Vec3> ctl_base;   // the control without the wall corrections
  std::array<long, 3> stride{};  // flat-index steps along i, j, k
  std::vector<WallPoint> wall;       // controlled wall points
  std::vector<WallPoint> measured;   // held walls' points: only measured
  std::vector<double> decay;         // per index l off a wall: the decay of the corrections
  // Sliding faces and edges (boundary_conditions.cpp).
  std::vector<FaceSurface> surfaces;
  std::vector<Slider> sliders;
  std::vector<EdgeCurve> curves;
  std::vector<EdgeSlider> edge_sliders;

  bool is_held(BlockFace w) const { return held_face[std::size_t(int(w))]; }
  // Whether point c lies in a held slab.
  bool held(const std::array<std::size_t, 3>& c) const {
    for (std::size_t d = 0; d < 3; ++d)
      if ((held_lo[d] && c[d] <= held_lo[d]) || (held_hi[d] && c[d] + held_hi[d] >= S.n[d] - 1)) return true;
    return false;
  }
  std::size_t line_point(const WallPoint& p, std::size_t l) const { return std::size_t(long(p.c) + long(l) * p.step); }
};

// setup.cpp
Problem load(const Grid3& initial, const Elliptic3dOptions& o);
void set_interior_control(Problem& pb, const Elliptic3dOptions& o);

// boundary_conditions.cpp
void add_sliding_faces(Problem& pb, const Elliptic3dOptions& o);
void add_sliding_edges(Problem& pb, const Elliptic3dOptions& o);
// The sliders' coordinates in state units: v(slide_at ...), faces' (u, v) pairs, then edges' t.
void slider_state(const Problem& pb, Eigen::VectorXd& v, Eigen::Index slide_at);
// Moves the sliders to the state v(slide_at ...), clamped to their faces and edges (in v too).
void place_sliders(Problem& pb, Eigen::VectorXd& v, Eigen::Index slide_at);
// Each slider's move to the foot of the perpendicular from its neighbour, in state units (`step`);
// returns the largest move over the spacing to that neighbour.
double slide_residual(Problem& pb, Eigen::VectorXd& step);
// Result figures of the sliding faces.
void sliding_figures(const Problem& pb, Elliptic3dResult& result);

// wall_control.cpp
void set_wall_modes(Problem& pb, const Elliptic3dOptions& o);
void find_wall_points(Problem& pb, const Elliptic3dOptions& o);
void wall_responses(Problem& pb, const Elliptic3dOptions& o);
// The first point's miss of its target: height along the normal, less its edge from the wall.
Vec3 miss(const Problem& pb, const WallPoint& p);
// The control functions of the controlled walls' lines from the corrections v(wall_at ...).
void apply_corrections(Problem& pb, const Eigen::VectorXd& v, Eigen::Index wall_at);
// The corrections' part of the fixed-point map (zero when frozen).
void take_misses(const Problem& pb, bool frozen, Eigen::VectorXd& f, Eigen::Index wall_at);
void wall_figures(const Problem& pb, Elliptic3dResult& result);

}  // namespace meshloom::structured::internal::elliptic3d
