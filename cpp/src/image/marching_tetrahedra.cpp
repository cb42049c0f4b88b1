#include "meshloom/image/marching_tetrahedra.hpp"

#include <algorithm>
#include <exception>
#include <thread>
#include <unordered_map>
#include <cmath>
#include <cstring>
#include <type_traits>
#include <limits>
#include <string>
#include <vector>

#include "meshloom/errors.hpp"

namespace meshloom::image {
namespace {

// Cube corners by bits (x = 1, y = 2, z = 4). The six tetrahedra of the Freudenthal split are the
// chains 0 -> a -> a|b -> 7 over the orderings of the axes; every edge of a chain joins a corner to
// one whose bits contain it, so an edge is named by its lower corner and its direction bits.
constexpr int kTets[6][4] = {{0, 1, 3, 7}, {0, 1, 5, 7}, {0, 2, 3, 7}, {0, 2, 6, 7}, {0, 4, 5, 7}, {0, 4, 6, 7}};
// Keeps vertices off the lattice points, so no two edges of a cut share a vertex position and no
// triangle degenerates (the displacement is at most this fraction of a voxel).
constexpr double kEndClamp = 1e-4;

// How the surface cuts one tetrahedron, for each of the 16 inside/outside patterns of its corners:
// the cut edges (corner pairs, lower bits first) and the triangles over them, already turned so
// that their normals point from the inside corners to the outside ones. A cut triangle never
// degenerates while its vertices stay strictly inside their edges, so its turning is the same for
// every position along the edges: it is decided once, at the edges' midpoints.
struct TetCut {
  int edges = 0;                // 0 (not cut), 3 (a triangle) or 4 (a quadrilateral)
  int edge[4][2] = {};
  int triangle[3] = {};         // edges == 3
  int diagonal02[2][3] = {};    // edges == 4: the split along edge 0 - edge 2,
  int diagonal13[2][3] = {};    // or along edge 1 - edge 3 (the shorter one is used)
};

using CutTable = std::array<std::array<TetCut, 16>, 6>;

CutTable make_cut_table() {
  CutTable table{};
  auto corner = [](int c) { return std::array<double, 3>{double(c & 1), double((c >> 1) & 1), double((c >> 2) & 1)}; };
  for (int t = 0; t < 6; ++t)
    for (int pattern = 0; pattern < 16; ++pattern) {
      TetCut& cut = table[std::size_t(t)][std::size_t(pattern)];
      int in[4], out[4], n_in = 0, n_out = 0;
      for (int m = 0; m < 4; ++m) ((pattern >> m) & 1 ? in[n_in++] : out[n_out++]) = kTets[t][m];
      if (n_in == 0 || n_out == 0) continue;
      std::array<double, 3> ci{0, 0, 0}, co{0, 0, 0};
      for (int m = 0; m < n_in; ++m) for (int a = 0; a < 3; ++a) ci[a] += corner(in[m])[a] / n_in;
      for (int m = 0; m < n_out; ++m) for (int a = 0; a < 3; ++a) co[a] += corner(out[m])[a] / n_out;
      auto set_edge = [&](int e, int a, int b) {
        cut.edge[e][0] = std::min(a, b);
        cut.edge[e][1] = std::max(a, b);
      };
      auto midpoint = [&](int e) {
        const auto a = corner(cut.edge[e][0]), b = corner(cut.edge[e][1]);
        return std::array<double, 3>{(a[0] + b[0]) / 2, (a[1] + b[1]) / 2, (a[2] + b[2]) / 2};
      };
      // Writes edges (a, b, c) into `tri`, swapped if their normal points inward.
      auto orient = [&](int a, int b, int c, int* tri) {
        const auto p = midpoint(a), q = midpoint(b), r = midpoint(c);
        const double u[3] = {q[0] - p[0], q[1] - p[1], q[2] - p[2]}, w[3] = {r[0] - p[0], r[1] - p[1], r[2] - p[2]};
        const double n[3] = {u[1] * w[2] - u[2] * w[1], u[2] * w[0] - u[0] * w[2], u[0] * w[1] - u[1] * w[0]};
        const bool keep = n[0] * (co[0] - ci[0]) + n[1] * (co[1] - ci[1]) + n[2] * (co[2] - ci[2]) >= 0;
        tri[0] = a, tri[1] = keep ? b : c, tri[2] = keep ? c : b;
      };
      if (n_in == 1 || n_out == 1) {
        const int lone = n_in == 1 ? in[0] : out[0];
        const int* others = n_in == 1 ? out : in;
        cut.edges = 3;
        for (int e = 0; e < 3; ++e) set_edge(e, lone, others[e]);
        orient(0, 1, 2, cut.triangle);
      } else {  // the quadrilateral in[0]-out[0], in[0]-out[1], in[1]-out[1], in[1]-out[0]
        cut.edges = 4;
        set_edge(0, in[0], out[0]), set_edge(1, in[0], out[1]), set_edge(2, in[1], out[1]), set_edge(3, in[1], out[0]);
        orient(0, 1, 2, cut.diagonal02[0]), orient(0, 2, 3, cut.diagonal02[1]);
        orient(0, 1, 3, cut.diagonal13[0]), orient(1, 2, 3, cut.diagonal13[1]);
      }
    }
  return table;
}

void check_geometry(const VoxelGeometry& g) {
  for (int a = 0; a < 3; ++a) {
    require(g.size[a] >= 1, "marching_tetrahedra: the volume is empty along axis " + std::to_string(a));
    require(std::isfinite(g.spacing[a]) && g.spacing[a] > 0,
            "marching_tetrahedra: spacing must be positive and finite along axis " + std::to_string(a));
    require(std::isfinite(g.origin[a]), "marching_tetrahedra: origin must be finite");
  }
  const auto& d = g.direction;
  require_finite(d.data(), 9, "marching_tetrahedra direction");
  const double det = d[0] * (d[4] * d[8] - d[5] * d[7]) - d[1] * (d[3] * d[8] - d[5] * d[6]) +
                     d[2] * (d[3] * d[7] - d[4] * d[6]);
  require(std::abs(std::abs(det) - 1.0) < 1e-6, "marching_tetrahedra: direction must be orthonormal (|det| = 1)");
}

// Inside flags of one row of voxels and their number; `finite` turns false on a NaN or inf. This is
// the one read of the volume; plain locals and restrict pointers keep the loop free of the reloads
// that the byte stores would otherwise force (they may alias anything).
template <class T>
long flag_row(const T* __restrict row, long n, double iso, std::uint8_t* __restrict out, bool& finite) {
  long inside = 0;
  bool ok = true;
  for (long i = 0; i < n; ++i) {
    const double v = double(row[i]);
    if constexpr (std::is_floating_point_v<T>) ok &= (v - v) == 0.0;  // false for NaN and inf
    const std::uint8_t f = v >= iso;
    out[i] = f;
    inside += f;
  }
  finite = ok;
  return inside;
}

template <class T>
TriangleSurface run(const T* values, const VoxelGeometry& g, double iso, const ProgressCallback& callback) {
  check_geometry(g);
  require(std::isfinite(iso), "marching_tetrahedra: iso-value must be finite");
  const long nx = long(g.size[0]), ny = long(g.size[1]), nz = long(g.size[2]);
  // Voxels outside the volume are outside the surface, which closes it where it meets the border.
  // Any value below the iso-value would do; below the border's voxels too keeps every cut of a border
  // edge on the volume's side of the half-voxel between, and reading only the six faces keeps the
  // volume to one pass (the marching itself).
  double lowest = iso;
  auto face_min = [&](long i0, long i1, long j0, long j1, long k0, long k1) {
    for (long k = k0; k < k1; ++k)
      for (long j = j0; j < j1; ++j)
        for (long i = i0; i < i1; ++i) {
          const double v = double(values[std::size_t(i) + std::size_t(nx) * (std::size_t(j) + std::size_t(ny) * std::size_t(k))]);
          if (v < lowest) lowest = v;  // NaN compares false: found by the marching pass
        }
  };
  face_min(0, nx, 0, ny, 0, 1), face_min(0, nx, 0, ny, nz - 1, nz);
  face_min(0, nx, 0, 1, 0, nz), face_min(0, nx, ny - 1, ny, 0, nz);
  face_min(0, 1, 0, ny, 0, nz), face_min(nx - 1, nx, 0, ny, 0, nz);
  const double pad = lowest - std::max(1.0, std::abs(lowest));  // strictly below, even for huge values
  // Padded lattice: points -1..n along each axis; planes hold (nx + 2) x (ny + 2) points.
  const long px = nx + 2, py = ny + 2;
  auto value = [&](long i, long j, long k) {
    if (i < 0 || j < 0 || k < 0 || i >= nx || j >= ny || k >= nz) return pad;
    return double(values[std::size_t(i) + std::size_t(nx) * (std::size_t(j) + std::size_t(ny) * std::size_t(k))]);
  };
  // Marches the cube slabs k_begin..k_end-1 (lattice planes k_begin..k_end) into `chunk`.
  struct Chunk {
    TriangleSurface surface;
    std::vector<std::pair<std::size_t, std::int64_t>> first_plane, last_plane;
  };
  static const CutTable cuts = make_cut_table();
  auto march = [&](long k_begin, long k_end, Chunk& chunk, Progress* progress) {
    // Inside flags of two padded lattice planes and the number of inside points of each row: rows
    // with none on all four corners' rows are skipped whole, which is most of a vessel image.
    std::vector<std::uint8_t> flags_lo(std::size_t(px * py), 0), flags_hi(std::size_t(px * py), 0);
    std::vector<long> count_lo(std::size_t(py), 0), count_hi(std::size_t(py), 0);
    // One padded lattice plane of inside flags, checking finiteness as the voxels are read (one
    // read of the volume in all; the pad rows and columns stay 0).
    auto fill_plane = [&](std::vector<std::uint8_t>& flags, std::vector<long>& counts, long k) {
      std::fill(counts.begin(), counts.end(), 0);
      if (k < 0 || k >= nz) {
        std::fill(flags.begin(), flags.end(), 0);
        return;
      }
      for (long j = 0; j < ny; ++j) {
        const T* row = values + std::size_t(nx) * (std::size_t(j) + std::size_t(ny) * std::size_t(k));
        std::uint8_t* out = flags.data() + std::size_t((j + 1) * px + 1);
        bool finite = true;
        counts[std::size_t(j + 1)] = flag_row(row, nx, iso, out, finite);
        if (!finite)
          for (long i = 0; i < nx; ++i)
            if (!std::isfinite(double(row[i])))
              throw InputError("marching_tetrahedra: the volume has a non-finite voxel at flat index " +
                               std::to_string(std::size_t(i) + std::size_t(nx) * (std::size_t(j) + std::size_t(ny) * std::size_t(k))));
      }
    };
    // Vertex ids of cut edges, by lower corner and direction bits (1..7), for two lattice planes.
    std::vector<std::int32_t> edges_lo(std::size_t(px * py * 7), -1), edges_hi(std::size_t(px * py * 7), -1);
    std::vector<std::size_t> used_lo, used_hi;  // the slots set, so a plane is reset in O(its cut edges)
    // Per cube row: which cubes straddle the iso-value (1), padded to whole 8-byte words.
    const std::size_t words = (std::size_t(px - 1) + 7) / 8;
    std::vector<std::uint8_t> some_in(std::size_t(px), 0), all_in(std::size_t(px), 0), straddles(words * 8, 0);

    TriangleSurface& surface = chunk.surface;
    fill_plane(flags_lo, count_lo, k_begin);
    for (long k = k_begin; k < k_end; ++k) {
      fill_plane(flags_hi, count_hi, k + 1);
      for (long j = -1; j < ny; ++j) {
        if (count_lo[std::size_t(j + 1)] + count_lo[std::size_t(j + 2)] + count_hi[std::size_t(j + 1)] +
                count_hi[std::size_t(j + 2)] == 0)
          continue;
        const std::size_t row0 = std::size_t((j + 1) * px), row1 = row0 + std::size_t(px);
        const std::uint8_t *a0 = &flags_lo[row0], *a1 = &flags_lo[row1], *b0 = &flags_hi[row0], *b1 = &flags_hi[row1];
        // Branch-free byte loops the compiler vectorises: a cube straddles when some of its corners
        // are inside and not all are.
        for (long x = 0; x < px; ++x) {
          some_in[std::size_t(x)] = a0[x] | a1[x] | b0[x] | b1[x];
          all_in[std::size_t(x)] = a0[x] & a1[x] & b0[x] & b1[x];
        }
        for (long x = 0; x + 1 < px; ++x)
          straddles[std::size_t(x)] = (some_in[std::size_t(x)] | some_in[std::size_t(x + 1)]) ^ (all_in[std::size_t(x)] & all_in[std::size_t(x + 1)]);
        for (std::size_t w = 0; w < words; ++w) {
          std::uint64_t word;
          std::memcpy(&word, &straddles[8 * w], 8);
          if (word == 0) continue;
          for (std::size_t x = 8 * w; x < 8 * w + 8; ++x) {
            if (!straddles[x]) continue;
            const long i = long(x) - 1;
            const int inside = a0[x] | (a0[x + 1] << 1) | (a1[x] << 2) | (a1[x + 1] << 3) | (b0[x] << 4) |
                               (b0[x + 1] << 5) | (b1[x] << 6) | (b1[x + 1] << 7);
            // Vertex on the edge from corner ca to corner cb (ca's bits contained in cb's).
            auto vertex = [&](int ca, int cb) -> std::int64_t {
              const int dir = ca ^ cb;
              const long ci = i + (ca & 1), cj = j + ((ca >> 1) & 1);
              const bool upper = ca & 4;
              const std::size_t slot = std::size_t(((cj + 1) * px + (ci + 1)) * 7 + (dir - 1));
              std::int32_t& id = (upper ? edges_hi : edges_lo)[slot];
              if (id >= 0) return id;
              (upper ? used_hi : used_lo).push_back(slot);
              const long ck = k + ((ca >> 2) & 1);
              const double va = value(ci, cj, ck);
              const double vb = value(ci + (dir & 1), cj + ((dir >> 1) & 1), ck + ((dir >> 2) & 1));
              const double t = std::clamp((iso - va) / (vb - va), kEndClamp, 1.0 - kEndClamp);
              const double ax = double(ci), ay = double(cj), az = double(ck);
              surface.points.push_back({ax + t * (dir & 1), ay + t * ((dir >> 1) & 1), az + t * ((dir >> 2) & 1)});
              // Ids within a chunk are 32-bit (half the memory of the edge tables); 2^31 vertices would
              // need some 50 GB of output anyway.
              if (surface.points.size() > std::size_t(std::numeric_limits<std::int32_t>::max()))
                throw MeshingError("marching_tetrahedra: more than 2^31 surface vertices in one half of the volume");
              id = std::int32_t(surface.points.size() - 1);
              return std::int64_t(id);
            };
            auto dist2 = [&](std::int64_t a, std::int64_t b) {
              const auto &p = surface.points[std::size_t(a)], &q = surface.points[std::size_t(b)];
              return (p[0] - q[0]) * (p[0] - q[0]) + (p[1] - q[1]) * (p[1] - q[1]) + (p[2] - q[2]) * (p[2] - q[2]);
            };
            for (int t = 0; t < 6; ++t) {
              const int* tet = kTets[t];
              const int pattern = ((inside >> tet[0]) & 1) | (((inside >> tet[1]) & 1) << 1) |
                                  (((inside >> tet[2]) & 1) << 2) | (((inside >> tet[3]) & 1) << 3);
              const TetCut& cut = cuts[std::size_t(t)][std::size_t(pattern)];
              if (cut.edges == 0) continue;
              std::int64_t id[4];
              for (int e = 0; e < cut.edges; ++e) id[e] = vertex(cut.edge[e][0], cut.edge[e][1]);
              auto emit = [&](const int* tri) { surface.triangles.push_back({id[tri[0]], id[tri[1]], id[tri[2]]}); };
              if (cut.edges == 3) {
                emit(cut.triangle);
              } else if (dist2(id[0], id[2]) <= dist2(id[1], id[3])) {  // split along the shorter diagonal
                emit(cut.diagonal02[0]), emit(cut.diagonal02[1]);
              } else {
                emit(cut.diagonal13[0]), emit(cut.diagonal13[1]);
              }
            }
          }
        }
      }
      count_lo.swap(count_hi);
      flags_lo.swap(flags_hi);
      // Vertices on the chunk's first and last lattice planes in the xy directions are shared with
      // the neighbouring chunks: remember them by slot for the merge.
      if (k == k_begin)
        for (std::size_t slot : used_lo)
          if (slot % 7 < 3) chunk.first_plane.emplace_back(slot, edges_lo[slot]);
      if (k + 1 == k_end)
        for (std::size_t slot : used_hi) chunk.last_plane.emplace_back(slot, edges_hi[slot]);
      for (std::size_t slot : used_lo) edges_lo[slot] = -1;  // the finished plane becomes the next upper one
      used_lo.clear();
      edges_lo.swap(edges_hi);
      used_lo.swap(used_hi);
      if (progress) progress->update(std::size_t(k + 2));
    }
  };

  // Two chunks of slabs on two threads (the work is streamed, so this halves the time), merged
  // by identifying the vertices of their shared lattice plane.
  Progress progress(callback, "marching tetrahedra", std::size_t(nz + 1));
  const long split = nz >= 8 ? (nz - 1) / 2 : nz;
  Chunk first, second;
  std::exception_ptr failure;
  std::thread worker;
  if (split < nz)
    worker = std::thread([&] {
      try {
        march(split, nz, second, nullptr);
      } catch (...) {
        failure = std::current_exception();
      }
    });
  try {
    march(-1, split, first, &progress);
  } catch (...) {
    if (worker.joinable()) worker.join();
    throw;
  }
  if (worker.joinable()) worker.join();
  if (failure) std::rethrow_exception(failure);
  progress.finish();
  TriangleSurface surface = std::move(first.surface);
  if (split < nz) {
    std::unordered_map<std::size_t, std::int64_t> shared(first.last_plane.begin(), first.last_plane.end());
    std::vector<std::int64_t> renumber(second.surface.points.size(), -1);
    surface.points.reserve(surface.points.size() + second.surface.points.size());
    surface.triangles.reserve(surface.triangles.size() + second.surface.triangles.size());
    for (const auto& [slot, id] : second.first_plane) {
      auto it = shared.find(slot);
      if (it != shared.end()) renumber[std::size_t(id)] = it->second;
    }
    for (std::size_t v = 0; v < renumber.size(); ++v)
      if (renumber[v] < 0) {
        renumber[v] = std::int64_t(surface.points.size());
        surface.points.push_back(second.surface.points[v]);
      }
    for (const auto& t : second.surface.triangles)
      surface.triangles.push_back({renumber[std::size_t(t[0])], renumber[std::size_t(t[1])], renumber[std::size_t(t[2])]});
  }

  // Index space -> patient space; a left-handed voxel frame mirrors, so turn every triangle back.
  const auto& d = g.direction;
  double m[9];
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) m[3 * r + c] = d[3 * r + c] * g.spacing[c];
  for (auto& p : surface.points) {
    const double a = p[0], b = p[1], c = p[2];
    p = {g.origin[0] + m[0] * a + m[1] * b + m[2] * c, g.origin[1] + m[3] * a + m[4] * b + m[5] * c,
         g.origin[2] + m[6] * a + m[7] * b + m[8] * c};
  }
  const double det = m[0] * (m[4] * m[8] - m[5] * m[7]) - m[1] * (m[3] * m[8] - m[5] * m[6]) + m[2] * (m[3] * m[7] - m[4] * m[6]);
  if (det < 0)
    for (auto& t : surface.triangles) std::swap(t[1], t[2]);
  return surface;
}

}  // namespace

TriangleSurface marching_tetrahedra(const float* values, const VoxelGeometry& g, double iso, const ProgressCallback& p) {
  return run(values, g, iso, p);
}
TriangleSurface marching_tetrahedra(const double* values, const VoxelGeometry& g, double iso, const ProgressCallback& p) {
  return run(values, g, iso, p);
}
TriangleSurface marching_tetrahedra(const std::uint8_t* values, const VoxelGeometry& g, double iso,
                                    const ProgressCallback& p) {
  return run(values, g, iso, p);
}

}  // namespace meshloom::image
