// elliptic_3d's walls: wall modes and held slabs, wall points, the Hilgenstock-White corrections
// and the response of each first point to them (see state.hpp for the parts).
#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "meshloom/errors.hpp"
#include "structured/elliptic_3d/state.hpp"

namespace meshloom::structured::internal::elliptic3d {
namespace {

// The first point's edge from the wall.
Vec3 first_edge(const Problem& pb, const WallPoint& p) { return sub(pb.S.p[pb.line_point(p, 1)], pb.S.p[p.c]); }

}  // namespace

void set_wall_modes(Problem& pb, const Elliptic3dOptions& o) {
  const Solver& S = pb.S;
  const auto& walls = pb.walls;
  const auto& names = axis_names;
  require(o.wall_mode != Elliptic3dWallMode::Hold || !walls.empty(),
          "hold: no walls to hold (give the wall faces in walls)");
  // Each wall's mode: wall_mode unless wall_modes names the face.
  auto& held_face = pb.held_face;
  std::array<bool, 6> listed{};
  for (BlockFace w : walls) held_face[std::size_t(int(w))] = o.wall_mode == Elliptic3dWallMode::Hold;
  for (const auto& [w, mode] : o.wall_modes) {
    const int f = int(w);
    require(f >= 0 && f < 6, "wall_modes: unknown face " + std::to_string(f));
    require(std::binary_search(walls.begin(), walls.end(), w),
            std::string("wall_modes: face ") + face_names[f] + " is not one of the walls");
    require(!listed[std::size_t(f)], std::string("wall_modes: face ") + face_names[f] + " is listed twice");
    require(known_mode(mode), std::string("wall_modes: unknown mode ") + std::to_string(int(mode)) + " for face " +
                                  face_names[f]);
    listed[std::size_t(f)] = true;
    held_face[std::size_t(f)] = mode == Elliptic3dWallMode::Hold;
  }
  auto is_held = [&](BlockFace w) { return pb.is_held(w); };
  const auto n_held = std::size_t(std::count_if(walls.begin(), walls.end(), is_held));
  const bool any_held = n_held > 0;
  pb.all_held = any_held && n_held == walls.size();
  require(any_held || o.hold_layers == 1,
          "hold_layers is for held walls (wall mode hold); Hilgenstock-White wall control moves the first layer");
  require(!pb.all_held || o.first_cell == 0, "first_cell: held walls keep the initial grid's first cells, so no height "
                                             "can be asked for (leave first_cell 0 with hold, or control a wall)");
  // Held slabs: per direction the layers held off its min and max faces. The unknowns are the
  // interior box less them, at least one layer thick in every direction.
  auto &held_lo = pb.held_lo, &held_hi = pb.held_hi;
  pb.box_first = S.first;
  pb.box_m = S.m;
  for (BlockFace w : walls)
    if (is_held(w)) (int(w) % 2 ? held_hi : held_lo)[std::size_t(int(w) / 2)] = std::size_t(o.hold_layers);
  for (std::size_t d = 0; d < 3; ++d) {
    require(held_lo[d] + held_hi[d] < S.m[d],
            "hold_layers " + std::to_string(o.hold_layers) + ": the layers held off the " + names[d] +
                " wall" + (held_lo[d] && held_hi[d] ? "s" : "") + " leave no free interior layer (" + names[d] +
                " has " + std::to_string(S.n[d]) + " points, " + std::to_string(3 + held_lo[d] + held_hi[d]) +
                " needed)");
    pb.box_first[d] += held_lo[d];
    pb.box_m[d] -= held_lo[d] + held_hi[d];
  }
}

void find_wall_points(Problem& pb, const Elliptic3dOptions& o) {
  const Solver& S = pb.S;
  const auto& names = axis_names;
  const auto& stride = pb.stride;
  auto& wall = pb.wall;
  const double corner_turn = 60 * M_PI / 180;  // turn of the wall between neighbours that makes a corner
  std::vector<int> claims(pb.N, 0);            // wall lines whose first point this is
  for (BlockFace w : pb.walls) {
    const std::size_t d = std::size_t(int(w) / 2), e1 = (d + 1) % 3, e2 = (d + 2) % 3;
    const bool at_max = int(w) % 2 == 1;
    const long side = at_max ? -1 : 1;
    std::array<std::size_t, 3> c{};
    c[d] = at_max ? S.n[d] - 1 : 0;
    for (std::size_t a = S.first[e1]; a < S.first[e1] + S.m[e1]; ++a)
      for (std::size_t b = S.first[e2]; b < S.first[e2] + S.m[e2]; ++b) {
        c[e1] = a;
        c[e2] = b;
        WallPoint p;
        p.c = S.at(c[0], c[1], c[2]);
        p.d = d;
        p.step = side * stride[d];
        const Vec3& centre = S.p[p.c];
        auto neighbour = [&](std::size_t e, long by) {
          std::array<long, 3> q{long(c[0]), long(c[1]), long(c[2])};
          q[e] += by;
          return S.p[S.master(q)];
        };
        bool corner = false;
        Vec3 t[3];
        for (std::size_t e : {e1, e2}) {
          const Vec3 ahead = sub(neighbour(e, 1), centre), behind = sub(centre, neighbour(e, -1));
          corner = corner || dot(ahead, behind) < std::cos(corner_turn) * std::sqrt(dot(ahead, ahead) * dot(behind, behind));
          t[e] = sub(neighbour(e, 1), neighbour(e, -1));
        }
        if (corner) continue;
        const Vec3 a_d = cross(t[e1], t[e2]);
        const double scale_n = pb.sign * double(side) / std::sqrt(dot(a_d, a_d));
        p.normal = {a_d[0] * scale_n, a_d[1] * scale_n, a_d[2] * scale_n};
        const Vec3 first = sub(S.p[std::size_t(long(p.c) + p.step)], centre);
        const double h = dot(first, p.normal);
        if (!(h > 0))
          throw InputError("elliptic_3d: the initial grid's first point off wall point " +
                           cell_text({c[0], c[1], c[2]}) + " is not on the grid's side of the wall");
        p.height = o.first_cell > 0 ? o.first_cell : h;
        p.held = pb.is_held(w);
        while (p.free + 2 < S.n[d] && S.unknown[std::size_t(long(p.c) + long(p.free + 1) * p.step)] >= 0) ++p.free;
        if (!p.held) ++claims[std::size_t(long(p.c) + p.step)];
        wall.push_back(std::move(p));
      }
  }
  // Held walls' lines are only measured (for the result), shared first points included: held,
  // nothing is iterated for them.
  for (auto& p : wall)
    if (p.held) pb.measured.push_back(std::move(p));
  // Where two controlled walls meet, a first point belongs to both lines: neither holds it. A first
  // point in a held slab stays where the slab has it.
  wall.erase(std::remove_if(wall.begin(), wall.end(),
                            [&](const WallPoint& p) {
                              return p.held || p.free == 0 || claims[std::size_t(long(p.c) + p.step)] > 1;
                            }),
             wall.end());
  for (BlockFace w : pb.walls) {  // after the shared points are gone, so a face left with none is told
    if (pb.is_held(w)) continue;
    const std::size_t d = std::size_t(int(w) / 2);
    const bool at_max = int(w) % 2 == 1;
    const bool any = std::any_of(wall.begin(), wall.end(),
                                 [&](const WallPoint& p) { return p.d == d && (p.step < 0) == at_max; });
    require(any, std::string("walls: face ") + (at_max ? "max " : "min ") + names[d] +
                     " has no wall point under control (all on edges, corners, first points shared with another "
                     "wall or held in another wall's slab)");
  }
}

void wall_responses(Problem& pb, const Elliptic3dOptions& o) {
  Solver& S = pb.S;
  auto& decay = pb.decay;
  decay.assign(*std::max_element(S.n.begin(), S.n.end()), 0.0);
  for (std::size_t l = 1; l < decay.size(); ++l) decay[l] = std::exp(-o.wall_decay * double(l - 1));
  // Under wall control the smoothing of the initial grid's control fades out toward the wall as the
  // corrections fade in, so an initial grid that already meets the wall targets starts near its
  // fixed point there (as in 2-D). Thomas-Middlecoff's control is no such fixed point: kept smoothed.
  if (o.interior_control && o.interior_source == InteriorControl::InitialGrid)
    for (const auto& p : pb.wall)
      for (std::size_t l = 1; l <= p.free; ++l) {
        const std::size_t q = pb.line_point(p, l);
        for (std::size_t x = 0; x < 3; ++x) S.ctl[q][x] = decay[l] * pb.ctl_exact[q][x] + (1 - decay[l]) * S.ctl[q][x];
      }
  pb.ctl_base = S.ctl;
  // The response of each first point: near a wall the rows are dominated by their neighbours along
  // the wall's index direction, so the line responds like a chain -u_l + w_out u_{l+1} + w_in u_{l-1}
  // = -f_l (u = 0 at both ends), f_l the push G_ee r_e / D of a unit correction of control e,
  // decayed. The tangential controls act through G_ee, which grows by orders of magnitude off a
  // wall: their corrections are scaled by G_ee(first point) / G_ee so that the push decays.
  // A line running into a held slab ends there (u = 0 at its last free point's outer neighbour).
  for (auto& p : pb.wall) {
    const std::size_t nl = S.n[p.d], last = p.free;
    std::vector<double> w_in(nl), diag(nl), w_out(nl);
    std::vector<Eigen::Matrix3d> rhs(nl, Eigen::Matrix3d::Zero());
    p.reach.assign(nl, Vec3{0, 0, 0});
    double g1[3] = {0, 0, 0};
    for (std::size_t l = 1; l <= last; ++l) {
      const std::size_t q = pb.line_point(p, l);
      const auto st = S.stencil(q);
      const auto M = S.metrics(st);
      const auto r = S.row(st, S.ctl[q]);
      const double D = 2 * (M.G[0][0] + M.G[1][1] + M.G[2][2]);
      w_out[l] = p.step > 0 ? r.plus[p.d] : r.minus[p.d];
      w_in[l] = p.step > 0 ? r.minus[p.d] : r.plus[p.d];
      diag[l] = -1;
      for (std::size_t e = 0; e < 3; ++e) {
        if (l == 1) g1[e] = M.G[e][e];
        p.reach[l][e] = decay[l] * (e == p.d ? 1.0 : std::min(1.0, g1[e] / M.G[e][e]));
        for (int x = 0; x < 3; ++x) rhs[l](x, Eigen::Index(e)) = -M.G[e][e] * M.rd[e][std::size_t(x)] / D * p.reach[l][e];
      }
    }
    for (std::size_t l = 2; l <= last; ++l) {  // Thomas, nine right-hand sides
      const double f = w_in[l] / diag[l - 1];
      diag[l] -= f * w_out[l - 1];
      rhs[l] -= f * rhs[l - 1];
    }
    Eigen::Matrix3d u = rhs[last] / diag[last];
    for (std::size_t l = last; l-- > 1;) u = (rhs[l] - w_out[l] * u) / diag[l];
    p.K = u;
    // Each control must push the first point along its own grid line (+e for a positive P_e).
    bool leaves = true;
    {
      const auto M = S.metrics(S.stencil(pb.line_point(p, 1)));
      for (std::size_t e = 0; e < 3; ++e)
        leaves = leaves && Eigen::Vector3d(M.rd[e][0], M.rd[e][1], M.rd[e][2]).dot(p.K.col(Eigen::Index(e))) > 0;
    }
    Eigen::FullPivLU<Eigen::Matrix3d> lu(p.K);
    if (!leaves || !lu.isInvertible())
      throw InputError("elliptic_3d: the initial grid's line off wall point " +
                       cell_text({p.c / (S.n[1] * S.n[2]), (p.c / S.n[2]) % S.n[1], p.c % S.n[2]}) +
                       " does not leave the wall; start from an unfolded body-fitted grid");
    p.K_inv = lu.inverse();
  }
}

Vec3 miss(const Problem& pb, const WallPoint& p) {
  const Vec3 v = first_edge(pb, p);
  return Vec3{p.height * p.normal[0] - v[0], p.height * p.normal[1] - v[1], p.height * p.normal[2] - v[2]};
}

void apply_corrections(Problem& pb, const Eigen::VectorXd& v, Eigen::Index wall_at) {
  if (pb.wall.empty()) return;
  Solver& S = pb.S;
  S.ctl = pb.ctl_base;
  for (std::size_t k = 0; k < pb.wall.size(); ++k) {
    const auto& p = pb.wall[k];
    const Eigen::Vector3d c = p.K_inv * v.segment(wall_at + Eigen::Index(3 * k), 3);
    for (std::size_t l = 1; l <= p.free; ++l) {
      Vec3& ctl = S.ctl[pb.line_point(p, l)];
      for (std::size_t e = 0; e < 3; ++e) ctl[e] += c(Eigen::Index(e)) * p.reach[l][e];
    }
  }
}

// The control part of the fixed-point map: a fraction `gain` of each first point's miss (zero
// once frozen), at most a quarter of its height per step. The chain's response is that of a
// converged line while the Picard iterate lags behind it, so full steps overshoot: gain 1
// diverges on a 33^3 shell asked for a 25 % higher first cell, 0.3-0.5 converge fastest on all
// the cases tried (shell, annulus, bump; python/meshloom/examples/elliptic_3d_walls.py). The cap keeps a steep
// initial lean (45 degrees and more) from being taken in one step.
void take_misses(const Problem& pb, bool frozen, Eigen::VectorXd& f, Eigen::Index wall_at) {
  const double gain = 0.4, max_move = 0.25;
  for (std::size_t k = 0; k < pb.wall.size(); ++k) {
    Vec3 e = frozen ? Vec3{0, 0, 0} : miss(pb, pb.wall[k]);
    e = {gain * e[0], gain * e[1], gain * e[2]};
    const double len = std::sqrt(dot(e, e)), lim = max_move * pb.wall[k].height;
    if (len > lim) e = {e[0] * lim / len, e[1] * lim / len, e[2] * lim / len};
    for (int x = 0; x < 3; ++x) f(wall_at + Eigen::Index(3 * k + std::size_t(x))) = e[std::size_t(x)];
  }
}

void wall_figures(const Problem& pb, Elliptic3dResult& result) {
  for (const auto& p : pb.all_held ? pb.measured : pb.wall) {
    const Vec3 v = first_edge(pb, p);
    const double h = dot(v, p.normal);
    const Vec3 lean{v[0] - h * p.normal[0], v[1] - h * p.normal[1], v[2] - h * p.normal[2]};
    result.wall_angle_max_deg = std::max(result.wall_angle_max_deg, std::atan2(std::sqrt(dot(lean, lean)), h) * 180 / M_PI);
    result.first_cell_max_error = std::max(result.first_cell_max_error, std::abs(h / p.height - 1));
  }
}

}  // namespace meshloom::structured::internal::elliptic3d
