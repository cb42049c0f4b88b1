// elliptic_3d's set-up: the options, the face lists and the initial grid, the unknowns and the
// interior control functions (see state.hpp for the parts).
#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "meshloom/errors.hpp"
#include "structured/elliptic_3d/state.hpp"
#include "structured/elliptic_3d/thomas_middlecoff.hpp"

namespace meshloom::structured::internal::elliptic3d {

const char* const axis_names[3] = {"i", "j", "k"};
const char* const face_names[6] = {"imin", "imax", "jmin", "jmax", "kmin", "kmax"};

namespace {

// A face list sorted, each face known, listed once and not a periodic direction's cut.
std::vector<BlockFace> checked_faces(const Solver& S, std::vector<BlockFace> faces, const std::string& label,
                                     const std::string& role) {
  const auto& names = axis_names;
  std::sort(faces.begin(), faces.end());
  require(std::adjacent_find(faces.begin(), faces.end()) == faces.end(), label + ": a face is listed twice");
  for (BlockFace w : faces) {
    const int f = int(w);
    require(f >= 0 && f < 6, label + ": unknown face " + std::to_string(f));
    const std::size_t d = std::size_t(f / 2);
    require(!S.periodic[d], label + ": the " + names[d] + " faces of a periodic " + names[d] + " are its cut, not " +
                                role);
  }
  return faces;
}

}  // namespace

Problem load(const Grid3& initial, const Elliptic3dOptions& o) {
  validate(initial, "initial grid");
  require(o.tolerance > 0, "tolerance must be positive");
  require(o.max_iterations > 0, "max_iterations must be positive");
  require(o.smoothing_passes >= 0, "smoothing_passes must be >= 0");
  require(std::isfinite(o.wall_decay) && o.wall_decay >= 0, "wall_decay must be >= 0");
  require(std::isfinite(o.sliding_margin) && o.sliding_margin >= 0 && o.sliding_margin < 1,
          "sliding_margin must be in [0, 1)");
  require(std::isfinite(o.first_cell) && o.first_cell >= 0, "first_cell must be >= 0 (0 keeps the initial heights)");
  require(known_mode(o.wall_mode), "wall_mode: unknown mode " + std::to_string(int(o.wall_mode)));
  require(o.hold_layers >= 1, "hold_layers must be >= 1, got " + std::to_string(o.hold_layers));
  Problem pb;
  Solver& S = pb.S;
  S.n = {initial.ni, initial.nj, initial.nk};
  S.periodic = o.periodic;
  const auto& names = axis_names;
  for (std::size_t d = 0; d < 3; ++d) {
    const std::size_t need = S.periodic[d] ? 4 : 3;
    require(S.n[d] >= need, std::string("elliptic_3d needs at least ") + std::to_string(need) + " points in " +
                                names[d] + (S.periodic[d] ? " (periodic)" : "") + ", got " + std::to_string(S.n[d]));
    S.first[d] = S.periodic[d] ? 0 : 1;
    S.m[d] = S.periodic[d] ? S.n[d] - 1 : S.n[d] - 2;
  }
  require(S.n[0] * S.n[1] * S.n[2] < (std::size_t(1) << 31), "elliptic_3d: the grid is too large");
  pb.walls = checked_faces(S, o.walls, "walls", "a wall");
  const auto& walls = pb.walls;
  for (BlockFace w : walls) {
    const std::size_t d = std::size_t(int(w) / 2);
    const bool both = std::count_if(walls.begin(), walls.end(), [&](BlockFace v) { return int(v) / 2 == int(d); }) == 2;
    require(!both || S.n[d] >= 4, std::string("walls on both ") + names[d] + " faces need at least 4 points in " +
                                      names[d] + ", got " + std::to_string(S.n[d]));
  }
  pb.sliding = checked_faces(S, o.sliding, "sliding", "a face to slide on");
  for (BlockFace w : pb.sliding)
    require(!std::binary_search(walls.begin(), walls.end(), w),
            std::string("sliding: face ") + face_names[int(w)] +
                " is also under wall control (a face either slides or is a wall)");
  set_wall_modes(pb, o);
  const std::size_t N = pb.N = S.n[0] * S.n[1] * S.n[2];
  S.p.resize(N);
  double scale = 0;
  for (std::size_t q = 0; q < N; ++q) {
    for (std::size_t x = 0; x < 3; ++x) {
      S.p[q][x] = initial.xyz[3 * q + x];
      scale = std::max(scale, std::abs(S.p[q][x]));
    }
  }
  S.collapsed = 1e-12 * scale;
  for (std::size_t d = 0; d < 3; ++d) {
    if (!S.periodic[d]) continue;
    for (std::size_t i = 0; i < S.n[0]; ++i)
      for (std::size_t j = 0; j < S.n[1]; ++j)
        for (std::size_t k = 0; k < S.n[2]; ++k) {
          std::array<std::size_t, 3> c{i, j, k};
          if (c[d] != S.n[d] - 1) continue;
          std::array<std::size_t, 3> f = c;
          f[d] = 0;
          const Vec3 gap = sub(S.p[S.at(i, j, k)], S.p[S.at(f[0], f[1], f[2])]);
          require(std::sqrt(dot(gap, gap)) <= 1e-9 * scale,
                  std::string("periodic ") + names[d] + ": the first and last planes must coincide (point " +
                      cell_text(c) + " differs from " + cell_text(f) + ")");
        }
  }
  S.sync_copies();  // copies exactly equal, not just within the tolerance
  pb.sign = S.orientation();
  {
    std::array<std::size_t, 3> cell;
    if (S.folded(pb.sign, cell))
      throw InputError("elliptic_3d: the initial grid has a folded or degenerate cell " + cell_text(cell) +
                       " (a corner Jacobian of the wrong sign or zero); start from an unfolded grid");
  }

  // Unknowns: the box of interior master points off the held slabs, numbered in tensor order for
  // the multigrid.
  S.unknown.assign(N, -1);
  auto& points = pb.points;
  for (std::size_t a = 0; a < pb.box_m[0]; ++a)
    for (std::size_t b = 0; b < pb.box_m[1]; ++b)
      for (std::size_t c = 0; c < pb.box_m[2]; ++c) {
        const std::size_t q = S.at(a + pb.box_first[0], b + pb.box_first[1], c + pb.box_first[2]);
        S.unknown[q] = long(points.size());
        points.push_back(q);
      }
  const std::size_t n = points.size();
  pb.stencils.resize(n);
  for (std::size_t u = 0; u < n; ++u) pb.stencils[u] = S.stencil(points[u]);
  pb.stride = {long(S.n[1] * S.n[2]), long(S.n[2]), 1};
  return pb;
}

void set_interior_control(Problem& pb, const Elliptic3dOptions& o) {
  Solver& S = pb.S;
  const auto& points = pb.points;
  const auto& stencils = pb.stencils;
  const std::size_t n = points.size();
  // Interior control from the initial grid or its boundary faces (Thomas-Middlecoff); P_d
  // smoothed across direction d (over the two other directions), where it carries the
  // distribution of the d-lines.
  S.ctl.assign(pb.N, Vec3{0, 0, 0});
  if (o.interior_control && o.interior_source == InteriorControl::ThomasMiddlecoff) {
    const std::vector<Vec3> tm = internal::thomas_middlecoff_3d(S.p, S.n, o.periodic);
    for (std::size_t u = 0; u < n; ++u) S.ctl[points[u]] = tm[points[u]];
  } else if (o.interior_control) {
    for (std::size_t u = 0; u < n; ++u) S.ctl[points[u]] = S.inverse_control(stencils[u]);
  }
  pb.ctl_exact = S.ctl;
  std::vector<Vec3> next;
  for (int pass = 0; pass < o.smoothing_passes && o.interior_control; ++pass) {
    next = S.ctl;
    for (std::size_t u = 0; u < n; ++u) {
      const auto& st = stencils[u];
      for (int d = 0; d < 3; ++d)
        for (int e = 0; e < 3; ++e) {
          if (e == d) continue;
          const std::size_t a = st[std::size_t(face(e, 1))], b = st[std::size_t(face(e, -1))];
          if (S.unknown[a] < 0 || S.unknown[b] < 0) continue;
          // Two half-weight passes per sweep, one per cross direction.
          double& v = next[points[u]][std::size_t(d)];
          v += 0.25 * (0.5 * (S.ctl[a][std::size_t(d)] + S.ctl[b][std::size_t(d)]) - S.ctl[points[u]][std::size_t(d)]);
        }
    }
    S.ctl.swap(next);
  }
}

}  // namespace meshloom::structured::internal::elliptic3d
