// elliptic_3d's sliding boundaries: points of sliding faces move on the initial face, points of
// sliding edges along the initial edge (see state.hpp for the parts).
#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "meshloom/errors.hpp"
#include "structured/elliptic_3d/state.hpp"

namespace meshloom::structured::internal::elliptic3d {
namespace {

// A sliding point keeps at least `sliding_margin` of its initial index distance from each edge
// of its face (from each corner on an edge): where the foot lies past an edge it stops there.
// A held slab's last layer is such an edge: the points up to it stay.
void bounds(const Problem& pb, double m, std::size_t e, double at, double& lo, double& hi) {
  const Solver& S = pb.S;
  const double first = double(pb.held_lo[e]), last = double(S.n[e] - 1 - pb.held_hi[e]);
  lo = S.periodic[e] ? -std::numeric_limits<double>::infinity() : first + m * (at - first);
  hi = S.periodic[e] ? std::numeric_limits<double>::infinity() : last - m * (last - at);
}

}  // namespace

// Sliding faces: per face its initial points as a surface; per master point off the face's
// edges its face coordinates (u, v), its interior neighbour and the face spacings that turn (u, v)
// into displacement units for the accelerated state.
void add_sliding_faces(Problem& pb, const Elliptic3dOptions& o) {
  const Solver& S = pb.S;
  const double m = o.sliding_margin;
  for (BlockFace w : pb.sliding) {
    const std::size_t d = std::size_t(int(w) / 2), e1 = (d + 1) % 3, e2 = (d + 2) % 3;
    const bool at_max = int(w) % 2 == 1;
    std::array<std::size_t, 3> c{};
    c[d] = at_max ? S.n[d] - 1 : 0;
    std::vector<Vec3> face_points;
    face_points.reserve(S.n[e1] * S.n[e2]);
    for (std::size_t a = 0; a < S.n[e1]; ++a)
      for (std::size_t b = 0; b < S.n[e2]; ++b) {
        c[e1] = a;
        c[e2] = b;
        face_points.push_back(S.p[S.at(c[0], c[1], c[2])]);
      }
    pb.surfaces.emplace_back(S.n[e1], S.n[e2], std::move(face_points), std::array<bool, 2>{S.periodic[e1], S.periodic[e2]});
    const FaceSurface& surface = pb.surfaces.back();
    for (std::size_t a = S.first[e1]; a < S.first[e1] + S.m[e1]; ++a)
      for (std::size_t b = S.first[e2]; b < S.first[e2] + S.m[e2]; ++b) {
        c[e1] = a;
        c[e2] = b;
        if (pb.held(c)) continue;
        Slider sl;
        sl.c = S.at(c[0], c[1], c[2]);
        sl.inner = std::size_t(long(sl.c) + (at_max ? -1 : 1) * pb.stride[d]);
        sl.surface = pb.surfaces.size() - 1;
        sl.u = double(a);
        sl.v = double(b);
        bounds(pb, m, e1, sl.u, sl.u_min, sl.u_max);
        bounds(pb, m, e2, sl.v, sl.v_min, sl.v_max);
        const Vec3 du = sub(surface.point(sl.u + 1, sl.v), surface.point(sl.u - 1, sl.v));
        const Vec3 dv = sub(surface.point(sl.u, sl.v + 1), surface.point(sl.u, sl.v - 1));
        sl.hu = 0.5 * std::sqrt(dot(du, du));
        sl.hv = 0.5 * std::sqrt(dot(dv, dv));
        require(sl.hu > 0 && sl.hv > 0, std::string("sliding: face ") + face_names[int(w)] +
                                            " has coincident points next to " + cell_text(c));
        pb.sliders.push_back(sl);
      }
  }
}

// Sliding edges: each block edge next to a sliding face (not across a periodic direction) as its
// initial polyline; per master point off its corners its edge coordinate t, the neighbour whose
// perpendicular foot it moves to and the edge spacing (displacement units for the state). Between
// two sliding faces the neighbour is the one diagonally into the block, so the line leaving the
// edge meets it at 90 degrees; between a sliding face and a wall or fixed face it is the one
// index into the sliding face, so the face's lines meet the edge at 90 degrees.
void add_sliding_edges(Problem& pb, const Elliptic3dOptions& o) {
  const Solver& S = pb.S;
  const double m = o.sliding_margin;
  const auto& sliding = pb.sliding;
  for (std::size_t e = 0; e < 3 && o.sliding_edges; ++e) {
    const std::size_t d1 = (e + 1) % 3, d2 = (e + 2) % 3;
    if (S.periodic[d1] || S.periodic[d2]) continue;  // no edge across a cut
    for (int s1 = 0; s1 < 2; ++s1)
      for (int s2 = 0; s2 < 2; ++s2) {
        auto slides = [&](std::size_t d, int s) {
          return std::binary_search(sliding.begin(), sliding.end(), static_cast<BlockFace>(2 * int(d) + s));
        };
        const bool slide1 = slides(d1, s1), slide2 = slides(d2, s2);
        if (!slide1 && !slide2) continue;
        std::array<std::size_t, 3> c{};
        c[d1] = s1 ? S.n[d1] - 1 : 0;
        c[d2] = s2 ? S.n[d2] - 1 : 0;
        std::vector<Vec3> edge_points;
        for (std::size_t a = 0; a < S.n[e]; ++a) {
          c[e] = a;
          edge_points.push_back(S.p[S.at(c[0], c[1], c[2])]);
        }
        pb.curves.emplace_back(std::move(edge_points), S.periodic[e]);
        const long in1 = (s1 ? -1 : 1) * pb.stride[d1], in2 = (s2 ? -1 : 1) * pb.stride[d2];
        const long inward = slide1 && slide2 ? in1 + in2 : (slide1 ? in2 : in1);
        for (std::size_t a = S.first[e]; a < S.first[e] + S.m[e]; ++a) {
          c[e] = a;
          if (pb.held(c)) continue;
          EdgeSlider es;
          es.c = S.at(c[0], c[1], c[2]);
          es.inner = std::size_t(long(es.c) + inward);
          es.curve = pb.curves.size() - 1;
          es.t = double(a);
          bounds(pb, m, e, es.t, es.t_min, es.t_max);
          const Vec3 dt = sub(pb.curves.back().point(es.t + 1), pb.curves.back().point(es.t - 1));
          es.h = 0.5 * std::sqrt(dot(dt, dt));
          require(es.h > 0, "sliding edges: coincident points on the edge next to " + cell_text(c));
          pb.edge_sliders.push_back(es);
        }
      }
  }
}

void slider_state(const Problem& pb, Eigen::VectorXd& v, Eigen::Index slide_at) {
  const std::size_t ns = pb.sliders.size();
  for (std::size_t k = 0; k < ns; ++k) {
    v(slide_at + Eigen::Index(2 * k)) = pb.sliders[k].u * pb.sliders[k].hu;
    v(slide_at + Eigen::Index(2 * k + 1)) = pb.sliders[k].v * pb.sliders[k].hv;
  }
  for (std::size_t k = 0; k < pb.edge_sliders.size(); ++k)
    v(slide_at + Eigen::Index(2 * ns + k)) = pb.edge_sliders[k].t * pb.edge_sliders[k].h;
}

// Sliding coordinates are clamped to their face's (or edge's) bounds, in the state too: a state
// left beyond a bound would have to walk back across it before the point moves again.
void place_sliders(Problem& pb, Eigen::VectorXd& v, Eigen::Index slide_at) {
  Solver& S = pb.S;
  const std::size_t ns = pb.sliders.size();
  for (std::size_t k = 0; k < ns; ++k) {
    Slider& sl = pb.sliders[k];
    sl.u = v(slide_at + Eigen::Index(2 * k)) / sl.hu;
    sl.v = v(slide_at + Eigen::Index(2 * k + 1)) / sl.hv;
    sl.u = std::min(sl.u_max, std::max(sl.u, sl.u_min));  // an accelerated step may leave the face
    sl.v = std::min(sl.v_max, std::max(sl.v, sl.v_min));
    v(slide_at + Eigen::Index(2 * k)) = sl.u * sl.hu;
    v(slide_at + Eigen::Index(2 * k + 1)) = sl.v * sl.hv;
    S.p[sl.c] = pb.surfaces[sl.surface].point(sl.u, sl.v);
  }
  for (std::size_t k = 0; k < pb.edge_sliders.size(); ++k) {
    EdgeSlider& es = pb.edge_sliders[k];
    es.t = std::min(es.t_max, std::max(v(slide_at + Eigen::Index(2 * ns + k)) / es.h, es.t_min));
    v(slide_at + Eigen::Index(2 * ns + k)) = es.t * es.h;
    S.p[es.c] = pb.curves[es.curve].point(es.t);
  }
}

double slide_residual(Problem& pb, Eigen::VectorXd& slide_step) {
  const Solver& S = pb.S;
  const std::size_t ns = pb.sliders.size();
  double slide_res = 0;
  for (std::size_t k = 0; k < ns; ++k) {
    const Slider& sl = pb.sliders[k];
    double u = sl.u, v = sl.v;
    pb.surfaces[sl.surface].project(S.p[sl.inner], u, v);
    u = std::clamp(u, sl.u_min, sl.u_max);
    v = std::clamp(v, sl.v_min, sl.v_max);
    const Vec3 foot = pb.surfaces[sl.surface].point(u, v);
    // Full steps to the foot, as in 2-D: a cap of a quarter index step per iteration changed
    // neither the iterations nor the folds of any case tried (box, sector, bump, shell, annulus).
    slide_step(Eigen::Index(2 * k)) = (u - sl.u) * sl.hu;
    slide_step(Eigen::Index(2 * k + 1)) = (v - sl.v) * sl.hv;
    const Vec3 move = sub(foot, S.p[sl.c]), edge = sub(S.p[sl.inner], S.p[sl.c]);
    slide_res = std::max(slide_res, std::sqrt(dot(move, move) / dot(edge, edge)));
  }
  for (std::size_t k = 0; k < pb.edge_sliders.size(); ++k) {
    const EdgeSlider& es = pb.edge_sliders[k];
    double t = es.t;
    pb.curves[es.curve].project(S.p[es.inner], t);
    t = std::clamp(t, es.t_min, es.t_max);
    const Vec3 foot = pb.curves[es.curve].point(t);
    slide_step(Eigen::Index(2 * ns + k)) = (t - es.t) * es.h;
    const Vec3 move = sub(foot, S.p[es.c]), edge = sub(S.p[es.inner], S.p[es.c]);
    slide_res = std::max(slide_res, std::sqrt(dot(move, move) / dot(edge, edge)));
  }
  return slide_res;
}

void sliding_figures(const Problem& pb, Elliptic3dResult& result) {
  for (const auto& sl : pb.sliders) {
    const Vec3 nrm = pb.surfaces[sl.surface].normal(sl.u, sl.v), edge = sub(pb.S.p[sl.inner], pb.S.p[sl.c]);
    const double h = std::abs(dot(edge, nrm)), lean = std::sqrt(std::max(0.0, dot(edge, edge) - h * h));
    result.sliding_angle_max_deg = std::max(result.sliding_angle_max_deg, std::atan2(lean, h) * 180 / M_PI);
  }
}

}  // namespace meshloom::structured::internal::elliptic3d
