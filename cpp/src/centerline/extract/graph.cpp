#include "centerline/extract/graph.hpp"

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <queue>
#include <tuple>

#include "centerline/extract/point_grid.hpp"
#include "centerline/extract/vec.hpp"
#include "internal/format.hpp"
#include "meshloom/errors.hpp"

namespace meshloom::centerline::extraction {

namespace {

// Center points closer than this many radii are linked: where the axis crosses an edge of the
// tetrahedrization, two faces that share no tetrahedron both see it.
constexpr double kProximity = 0.5;
constexpr std::size_t kNearest = 3;  // proximity links per center point, the nearest ones
// A line end without a direction (a piece shorter than half its radius) joins the nearest point of
// another piece within this many radii.
constexpr double kShortPieceReach = 1.0;
// Branch points: each branch's axis is fitted to its center points kFitFrom to kFitTo radii (the
// parent's) from the junction, the branch point moves to where the axes meet (kMaxBranchPointMove
// radii at most), and the center points closer than kFitFrom to it give way to a straight piece.
// Nearer points lie in the junction's confusion; farther ones bend away on curved branches
// (measured on Ys of 30-120 degrees, curved daughters and the tree phantom: 0.75-2 radii gave
// branch points within 0.4 radii, exact on straight branches; the moves were below 0.5 radii).
// An axis needs kFitPoints center points (2 let a thin, noisy daughter's two points throw a
// junction of the tree phantom 4 voxels off; 4 left too few on another).
constexpr double kFitFrom = 0.75;
constexpr double kFitTo = 2.0;
constexpr double kMaxBranchPointMove = 1.5;
constexpr std::size_t kFitPoints = 3;

struct Dsu {
  std::vector<int> up;
  explicit Dsu(std::size_t n) : up(n) { std::iota(up.begin(), up.end(), 0); }
  int find(int a) {
    while (up[std::size_t(a)] != a) a = up[std::size_t(a)] = up[std::size_t(up[std::size_t(a)])];
    return a;
  }
  bool join(int a, int b) {
    a = find(a);
    b = find(b);
    if (a == b) return false;
    up[std::size_t(std::max(a, b))] = std::min(a, b);
    return true;
  }
};

// The line graph: a forest over the center points.
struct Forest {
  std::vector<Point> x;
  std::vector<double> r;
  std::vector<std::vector<int>> adj;
  std::vector<char> alive;

  int degree(int i) const { return int(adj[std::size_t(i)].size()); }
  std::size_t size() const { return x.size(); }
  void link(int a, int b) {
    adj[std::size_t(a)].push_back(b);
    adj[std::size_t(b)].push_back(a);
  }
  void unlink(int a, int b) {
    auto& ea = adj[std::size_t(a)];
    auto& eb = adj[std::size_t(b)];
    ea.erase(std::find(ea.begin(), ea.end(), b));
    eb.erase(std::find(eb.begin(), eb.end(), a));
  }
  void kill(int i) {
    while (!adj[std::size_t(i)].empty()) unlink(i, adj[std::size_t(i)].back());
    alive[std::size_t(i)] = 0;
  }
  // The nodes from `from` through `next` and on along nodes of degree 2, up to the first node of
  // another degree or past max_length (mm) of path.
  std::vector<int> walk(int from, int next, double max_length = std::numeric_limits<double>::infinity()) const {
    std::vector<int> path{from, next};
    double length = distance(x[std::size_t(from)], x[std::size_t(next)]);
    while (degree(path.back()) == 2 && length < max_length && path.size() <= size()) {
      const auto& e = adj[std::size_t(path.back())];
      const int step = e[0] == path[path.size() - 2] ? e[1] : e[0];
      length += distance(x[std::size_t(path.back())], x[std::size_t(step)]);
      path.push_back(step);
    }
    return path;
  }
  double path_length(const std::vector<int>& path) const {
    double length = 0;
    for (std::size_t k = 1; k < path.size(); ++k) length += distance(x[std::size_t(path[k - 1])], x[std::size_t(path[k])]);
    return length;
  }
  std::vector<int> components(int& count) const {
    std::vector<int> label(size(), -1);
    count = 0;
    std::vector<int> stack;
    for (std::size_t s = 0; s < size(); ++s) {
      if (!alive[s] || label[s] >= 0) continue;
      label[s] = count;
      stack.assign(1, int(s));
      while (!stack.empty()) {
        const int v = stack.back();
        stack.pop_back();
        for (int w : adj[std::size_t(v)])
          if (label[std::size_t(w)] < 0) {
            label[std::size_t(w)] = count;
            stack.push_back(w);
          }
      }
      ++count;
    }
    return label;
  }
};

// Links through shared tetrahedra and by proximity; the shortest spanning forest of them.
std::size_t span(Forest& f, const std::vector<GraphNode>& nodes) {
  std::vector<std::pair<int, int>> edges;
  std::vector<std::pair<std::int32_t, int>> by_cell;
  for (std::size_t i = 0; i < nodes.size(); ++i)
    for (std::int32_t c : nodes[i].cells)
      if (c >= 0) by_cell.emplace_back(c, int(i));
  std::sort(by_cell.begin(), by_cell.end());
  for (std::size_t s = 0; s < by_cell.size();) {
    std::size_t e = s;
    while (e < by_cell.size() && by_cell[e].first == by_cell[s].first) ++e;
    for (std::size_t a = s; a < e; ++a)
      for (std::size_t b = a + 1; b < e; ++b) edges.emplace_back(by_cell[a].second, by_cell[b].second);
    s = e;
  }
  const PointGrid grid(f.x, 0.5 * kProximity * median_of(f.r));
  std::vector<std::pair<double, int>> near;
  for (std::size_t i = 0; i < f.size(); ++i) {
    near.clear();
    grid.visit_box(f.x[i], kProximity * f.r[i], [&](std::uint32_t j) {
      const double d = distance(f.x[i], f.x[j]);
      if (j != i && d < kProximity * std::min(f.r[i], f.r[j])) near.emplace_back(d, int(j));
    });
    const std::size_t keep = std::min<std::size_t>(near.size(), kNearest);
    std::partial_sort(near.begin(), near.begin() + std::ptrdiff_t(keep), near.end());
    for (std::size_t k = 0; k < keep; ++k) edges.emplace_back(int(i), near[k].second);
  }
  for (auto& e : edges)
    if (e.first > e.second) std::swap(e.first, e.second);
  std::sort(edges.begin(), edges.end());
  edges.erase(std::unique(edges.begin(), edges.end()), edges.end());
  std::vector<std::tuple<double, int, int>> weighted;
  weighted.reserve(edges.size());
  for (const auto& [a, b] : edges) weighted.emplace_back(distance(f.x[std::size_t(a)], f.x[std::size_t(b)]), a, b);
  std::sort(weighted.begin(), weighted.end());
  Dsu dsu(f.size());
  for (const auto& [length, a, b] : weighted)
    if (dsu.join(a, b)) f.link(a, b);
  return edges.size();
}

// Removes leaf paths shorter than `factor` local radii that end at a node of degree >= 3, the
// shortest first (so that the hairs of a line go before its ends could look like spurs); the local
// radius is the larger of the junction's and the path's median. Returns how many.
std::size_t prune_spurs(Forest& f, double factor) {
  using Entry = std::pair<double, int>;  // (path length, leaf)
  std::priority_queue<Entry, std::vector<Entry>, std::greater<Entry>> queue;
  auto spur = [&](int leaf, double& length, std::vector<int>& path) {
    if (!f.alive[std::size_t(leaf)] || f.degree(leaf) != 1) return false;
    path = f.walk(leaf, f.adj[std::size_t(leaf)][0]);
    length = f.path_length(path);
    return f.degree(path.back()) >= 3;
  };
  std::vector<int> path;
  for (std::size_t leaf = 0; leaf < f.size(); ++leaf) {
    double length;
    if (spur(int(leaf), length, path)) queue.emplace(length, int(leaf));
  }
  std::size_t removed = 0;
  while (!queue.empty()) {
    const auto [queued, leaf] = queue.top();
    queue.pop();
    double length;
    if (!spur(leaf, length, path)) continue;
    if (length > queued) {  // it grew since (a junction on its way lost a spur): look again later
      queue.emplace(length, leaf);
      continue;
    }
    std::vector<double> radii;
    for (std::size_t k = 0; k + 1 < path.size(); ++k) radii.push_back(f.r[std::size_t(path[k])]);
    const int junction = path.back();
    if (length >= factor * std::max(f.r[std::size_t(junction)], median_of(radii))) continue;
    for (std::size_t k = 0; k + 1 < path.size(); ++k) f.kill(path[k]);
    ++removed;
  }
  return removed;
}

// Joins line ends to other pieces (see extract.hpp, step 3), in rounds until none joins; each
// round joins every end once at most, the cheapest joins (distance / cosine) first.
std::size_t close_gaps(Forest& f, double reach, double cos_angle) {
  std::size_t closed = 0;
  for (int round = 0; round < 16; ++round) {
    int count = 0;
    const auto label = f.components(count);
    if (count < 2) break;
    std::vector<Point> alive_x;
    std::vector<int> alive_id;
    for (std::size_t i = 0; i < f.size(); ++i)
      if (f.alive[i]) {
        alive_x.push_back(f.x[i]);
        alive_id.push_back(int(i));
      }
    const PointGrid grid(alive_x, median_of(f.r));
    std::vector<std::tuple<double, int, int>> joins;
    for (std::size_t e = 0; e < f.size(); ++e) {
      if (!f.alive[e] || f.degree(int(e)) > 1) continue;
      const double re = f.r[e];
      Point direction{0, 0, 0};
      bool directed = false;
      if (f.degree(int(e)) == 1) {
        const auto path = f.walk(int(e), f.adj[e][0], 2 * re);
        if (f.path_length(path) >= 0.5 * re) {
          direction = unit(f.x[e] - f.x[std::size_t(path.back())]);
          directed = true;
        }
      }
      const double limit = directed ? reach * re : kShortPieceReach * re;
      grid.visit_box(f.x[e], limit, [&](std::uint32_t k) {
        const int q = alive_id[k];
        if (label[std::size_t(q)] == label[e]) return;
        const Point to = f.x[std::size_t(q)] - f.x[e];
        const double d = length(to);
        if (d > limit) return;
        const double c = directed ? (to | direction) / std::max(d, 1e-300) : 1.0;
        if (directed && c < cos_angle) return;
        joins.emplace_back(d / c, int(e), q);
      });
    }
    std::sort(joins.begin(), joins.end());
    Dsu dsu{std::size_t(count)};
    std::vector<char> used(f.size(), 0);
    std::size_t now = 0;
    for (const auto& [cost, e, q] : joins) {
      if (used[std::size_t(e)]) continue;
      if (!dsu.join(label[std::size_t(e)], label[std::size_t(q)])) continue;
      f.link(e, q);
      used[std::size_t(e)] = 1;
      ++now;
    }
    closed += now;
    if (now == 0) break;
  }
  return closed;
}

// Merges branch points joined by a path shorter than `factor` radii into one (at the midpoint).
std::size_t merge_branch_points(Forest& f, double factor) {
  std::size_t merged = 0;
  for (bool changed = true; changed;) {
    changed = false;
    for (std::size_t a = 0; a < f.size() && !changed; ++a) {
      if (!f.alive[a] || f.degree(int(a)) < 3) continue;
      for (int next : std::vector<int>(f.adj[a])) {
        const auto path = f.walk(int(a), next);
        const int b = path.back();
        if (b == int(a) || f.degree(b) < 3) continue;
        if (f.path_length(path) >= factor * std::max(f.r[a], f.r[std::size_t(b)])) continue;
        for (std::size_t k = 1; k + 1 < path.size(); ++k) f.kill(path[k]);
        if (path.size() == 2) f.unlink(int(a), b);
        f.x[a] = 0.5 * (f.x[a] + f.x[std::size_t(b)]);
        f.r[a] = std::max(f.r[a], f.r[std::size_t(b)]);
        for (int w : std::vector<int>(f.adj[std::size_t(b)])) {
          f.unlink(b, w);
          f.link(int(a), w);
        }
        f.kill(b);
        ++merged;
        changed = true;
        break;
      }
    }
  }
  return merged;
}

// The axis of a branch near its junction: the nodes of `path` (which starts at the junction) at
// path distance [from, to] from it, as a centroid and a unit direction; false with fewer than
// kFitPoints.
bool fit_axis(const Forest& f, const std::vector<int>& path, double from, double to, Point& centre, Point& direction) {
  std::vector<Point> use;
  double s = 0;
  for (std::size_t k = 1; k < path.size(); ++k) {
    s += distance(f.x[std::size_t(path[k - 1])], f.x[std::size_t(path[k])]);
    if (s >= from && s <= to) use.push_back(f.x[std::size_t(path[k])]);
  }
  if (use.size() < kFitPoints) return false;
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const Point& p : use) mean += Eigen::Vector3d(p[0], p[1], p[2]);
  mean /= double(use.size());
  Eigen::Matrix3d scatter = Eigen::Matrix3d::Zero();
  for (const Point& p : use) {
    const Eigen::Vector3d d = Eigen::Vector3d(p[0], p[1], p[2]) - mean;
    scatter += d * d.transpose();
  }
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(scatter);
  const Eigen::Vector3d axis = eig.eigenvectors().col(2);
  centre = {mean[0], mean[1], mean[2]};
  direction = {axis[0], axis[1], axis[2]};
  return true;
}

// The least-squares meeting point of lines (centre, direction); false when they are (nearly) parallel.
bool meeting_point(const std::vector<std::pair<Point, Point>>& lines, Point& out) {
  Eigen::Matrix3d a = Eigen::Matrix3d::Zero();
  Eigen::Vector3d b = Eigen::Vector3d::Zero();
  for (const auto& [c, d] : lines) {
    const Eigen::Vector3d dv(d[0], d[1], d[2]);
    const Eigen::Matrix3d m = Eigen::Matrix3d::Identity() - dv * dv.transpose();
    a += m;
    b += m * Eigen::Vector3d(c[0], c[1], c[2]);
  }
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(a);
  if (!(eig.eigenvalues()[0] > 0.02)) return false;
  const Eigen::Vector3d x = a.ldlt().solve(b);
  out = {x[0], x[1], x[2]};
  return std::isfinite(x[0]) && std::isfinite(x[1]) && std::isfinite(x[2]);
}

}  // namespace

RawTree build_tree(const std::vector<GraphNode>& nodes, const ExtractOptions& options, ExtractStats& stats) {
  RawTree tree;
  Forest f;
  for (const auto& n : nodes) {
    f.x.push_back(n.position);
    f.r.push_back(n.radius);
  }
  f.adj.assign(nodes.size(), {});
  f.alive.assign(nodes.size(), 1);
  if (nodes.empty()) throw MeshingError("centerlines: no center points");
  stats.links = span(f, nodes);
  stats.spurs_removed = prune_spurs(f, options.spur_length);
  stats.gaps_closed = close_gaps(f, options.gap_distance, std::cos(options.gap_angle * M_PI / 180));
  stats.spurs_removed += prune_spurs(f, options.spur_length);
  for (std::size_t i = 0; i < f.size(); ++i)
    if (f.degree(int(i)) == 0) f.alive[i] = 0;
  stats.branch_points_merged = merge_branch_points(f, options.spur_length);

  // The piece kept: the one nearest the root point, or the longest.
  int count = 0;
  const auto label = f.components(count);
  if (count == 0) throw MeshingError("centerlines: the center points form no line (every piece is a single point)");
  std::vector<double> piece_length(std::size_t(count), 0.0);
  for (std::size_t i = 0; i < f.size(); ++i)
    for (int j : f.adj[i])
      if (j > int(i)) piece_length[std::size_t(label[i])] += distance(f.x[i], f.x[std::size_t(j)]);
  int kept = int(std::max_element(piece_length.begin(), piece_length.end()) - piece_length.begin());
  if (options.root) {
    double best = std::numeric_limits<double>::infinity();
    for (std::size_t i = 0; i < f.size(); ++i)
      if (f.alive[i] && distance(f.x[i], *options.root) < best) {
        best = distance(f.x[i], *options.root);
        kept = label[i];
      }
  }
  for (int c = 0; c < count; ++c)
    if (c != kept) {
      ++stats.pieces_dropped;
      stats.length_dropped += piece_length[std::size_t(c)];
    }
  for (std::size_t i = 0; i < f.size(); ++i)
    if (f.alive[i] && label[i] != kept) f.kill(int(i));

  // The root end: nearest the root point, or the thickest (median estimate over 3 radii inward).
  std::vector<double> radii;
  for (std::size_t i = 0; i < f.size(); ++i)
    if (f.alive[i]) radii.push_back(f.r[i]);
  const double typical = median_of(radii);
  if (piece_length[std::size_t(kept)] < options.spur_length * typical)
    throw MeshingError("centerlines: no line longer than " + internal::fmt(options.spur_length) +
                       " radii was found (the longest is " + internal::fmt(piece_length[std::size_t(kept)]) +
                       " mm, radius " + internal::fmt(typical) + " mm)");
  int root = -1;
  double best = -1;
  for (std::size_t i = 0; i < f.size(); ++i) {
    if (!f.alive[i] || f.degree(int(i)) != 1) continue;
    double score;
    if (options.root) {
      score = -distance(f.x[i], *options.root);
    } else {
      std::vector<double> near;
      for (int k : f.walk(int(i), f.adj[i][0], 3 * f.r[i])) near.push_back(f.r[std::size_t(k)]);
      score = median_of(near);
    }
    if (score > best || root < 0) {
      best = score;
      root = int(i);
    }
  }

  if (root < 0) throw MeshingError("centerlines: the line graph has no end to start from");

  // Branches from the root outward; then each branch point moved to its branches' meeting point.
  struct Run {
    std::vector<int> nodes;
    std::int64_t parent;
  };
  std::vector<Run> runs;
  std::vector<std::tuple<int, int, std::int64_t>> todo{{root, f.adj[std::size_t(root)][0], -1}};
  for (std::size_t t = 0; t < todo.size(); ++t) {
    const auto [from, next, parent] = todo[t];
    Run run{f.walk(from, next), parent};
    const int end = run.nodes.back();
    if (f.degree(end) >= 3)
      for (int w : f.adj[std::size_t(end)])
        if (w != run.nodes[run.nodes.size() - 2]) todo.emplace_back(end, w, std::int64_t(runs.size()));
    runs.push_back(std::move(run));
  }
  const std::size_t nb = runs.size();
  std::vector<Point> joint(nb);           // refined position of each branch's last point (if a branch point)
  std::vector<double> zone(nb, 0.0);      // junction zone at each branch's last point (mm)
  std::vector<double> joint_radius(nb, 0.0);
  for (std::size_t b = 0; b < nb; ++b) {
    const int j = runs[b].nodes.back();
    joint[b] = f.x[std::size_t(j)];
    std::vector<std::vector<int>> arms;  // paths starting at the junction
    arms.emplace_back(runs[b].nodes.rbegin(), runs[b].nodes.rend());
    for (std::size_t d = 0; d < nb; ++d)
      if (runs[d].parent == std::int64_t(b)) arms.push_back(runs[d].nodes);
    if (arms.size() < 3) continue;
    std::vector<double> near;
    for (int k : f.walk(j, arms[0][1], 3 * f.r[std::size_t(j)])) near.push_back(f.r[std::size_t(k)]);
    const double rj = median_of(near);
    joint_radius[b] = rj;
    zone[b] = kFitFrom * rj;
    std::vector<std::pair<Point, Point>> lines;
    for (const auto& arm : arms) {
      Point c, d;
      if (fit_axis(f, arm, kFitFrom * rj, kFitTo * rj, c, d)) lines.emplace_back(c, d);
    }
    Point meet;
    if (lines.size() >= 2 && meeting_point(lines, meet) && distance(meet, joint[b]) <= kMaxBranchPointMove * rj)
      joint[b] = meet;
  }
  for (std::size_t b = 0; b < nb; ++b) {
    const auto& run = runs[b].nodes;
    RawBranch out;
    out.parent = runs[b].parent;
    out.has_daughters = f.degree(run.back()) >= 3;
    const double head = out.parent >= 0 ? zone[std::size_t(out.parent)] : 0.0;
    const double tail = out.has_daughters ? zone[b] : 0.0;
    const double total = f.path_length(run);
    double s = 0;
    for (std::size_t k = 0; k < run.size(); ++k) {
      if (k > 0) s += distance(f.x[std::size_t(run[k - 1])], f.x[std::size_t(run[k])]);
      const bool first = k == 0, last = k + 1 == run.size();
      if (!first && !last && (s < head || total - s < tail)) continue;  // inside a junction zone
      Point p = f.x[std::size_t(run[k])];
      double r = f.r[std::size_t(run[k])];
      if (first && out.parent >= 0) {
        p = joint[std::size_t(out.parent)];
        r = joint_radius[std::size_t(out.parent)];
      }
      if (last && out.has_daughters) {
        p = joint[b];
        r = joint_radius[b];
      }
      out.points.push_back(p);
      out.radius.push_back(r);
    }
    tree.branches.push_back(std::move(out));
  }
  return tree;
}

}  // namespace meshloom::centerline::extraction
