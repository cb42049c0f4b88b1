#pragma once
// 3-vectors, 3x3 blocks and (cyclic) block-tridiagonal solves for the 3-D line-implicit sweeps:
// the 3x3 counterpart of block_tridiagonal.hpp.
#include <array>
#include <cmath>
#include <vector>

namespace meshloom::internal {

struct V3 {
  double x = 0, y = 0, z = 0;
};
struct M3 {  // row-major
  std::array<double, 9> m{};
  static M3 identity(double s = 1.0) { return {{s, 0, 0, 0, s, 0, 0, 0, s}}; }
  static M3 rows(V3 a, V3 b, V3 c) { return {{a.x, a.y, a.z, b.x, b.y, b.z, c.x, c.y, c.z}}; }
  static M3 columns(V3 a, V3 b, V3 c) { return {{a.x, b.x, c.x, a.y, b.y, c.y, a.z, b.z, c.z}}; }
  static M3 diagonal(double a, double b, double c) { return {{a, 0, 0, 0, b, 0, 0, 0, c}}; }
  double operator()(int r, int c) const { return m[std::size_t(3 * r + c)]; }
};

inline V3 operator+(V3 u, V3 v) { return {u.x + v.x, u.y + v.y, u.z + v.z}; }
inline V3 operator-(V3 u, V3 v) { return {u.x - v.x, u.y - v.y, u.z - v.z}; }
inline V3 operator*(double s, V3 v) { return {s * v.x, s * v.y, s * v.z}; }
inline double dot(V3 u, V3 v) { return u.x * v.x + u.y * v.y + u.z * v.z; }
inline V3 cross(V3 u, V3 v) { return {u.y * v.z - u.z * v.y, u.z * v.x - u.x * v.z, u.x * v.y - u.y * v.x}; }
inline double norm(V3 v) { return std::sqrt(dot(v, v)); }

inline M3 operator+(const M3& a, const M3& b) {
  M3 r;
  for (std::size_t k = 0; k < 9; ++k) r.m[k] = a.m[k] + b.m[k];
  return r;
}
inline M3 operator-(const M3& a, const M3& b) {
  M3 r;
  for (std::size_t k = 0; k < 9; ++k) r.m[k] = a.m[k] - b.m[k];
  return r;
}
inline M3 operator*(double s, const M3& a) {
  M3 r;
  for (std::size_t k = 0; k < 9; ++k) r.m[k] = s * a.m[k];
  return r;
}
inline V3 operator*(const M3& a, V3 v) {
  return {a(0, 0) * v.x + a(0, 1) * v.y + a(0, 2) * v.z, a(1, 0) * v.x + a(1, 1) * v.y + a(1, 2) * v.z,
          a(2, 0) * v.x + a(2, 1) * v.y + a(2, 2) * v.z};
}
inline M3 operator*(const M3& a, const M3& b) {
  M3 r;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      r.m[std::size_t(3 * i + j)] = a(i, 0) * b(0, j) + a(i, 1) * b(1, j) + a(i, 2) * b(2, j);
  return r;
}
inline M3 inverse(const M3& a) {
  // Columns of the inverse are the cross products of the rows over the determinant.
  const V3 r0{a(0, 0), a(0, 1), a(0, 2)}, r1{a(1, 0), a(1, 1), a(1, 2)}, r2{a(2, 0), a(2, 1), a(2, 2)};
  const V3 c0 = cross(r1, r2), c1 = cross(r2, r0), c2 = cross(r0, r1);
  const double k = 1.0 / dot(r0, c0);
  return M3::columns(k * c0, k * c1, k * c2);
}

// The block-LU factors of L[k] x[k-1] + D[k] x[k] + U[k] x[k+1] = r[k], k = 0..n-1 (L[0] and
// U[n-1] unused), kept so that several right-hand sides cost only matrix-vector products. Block
// Thomas algorithm without pivoting: the systems here are diagonally dominant.
class BlockTridiagonal {
public:
  void factor(const M3* L, const M3* D, const M3* U, std::size_t n) {
    n_ = n;
    dinv_.resize(n), m_.resize(n), u_.assign(U, U + n);
    dinv_[0] = inverse(D[0]);
    for (std::size_t k = 1; k < n; ++k) {
      m_[k] = L[k] * dinv_[k - 1];
      dinv_[k] = inverse(D[k] - m_[k] * U[k - 1]);
    }
  }
  // Replaces r[0..n) by the solution.
  void solve(V3* r) const {
    for (std::size_t k = 1; k < n_; ++k) r[k] = r[k] - m_[k] * r[k - 1];
    r[n_ - 1] = dinv_[n_ - 1] * r[n_ - 1];
    for (std::size_t k = n_ - 1; k-- > 0;) r[k] = dinv_[k] * (r[k] - u_[k] * r[k + 1]);
  }

private:
  std::size_t n_ = 0;
  std::vector<M3> dinv_, m_, u_;
};

inline void solve_block_tridiagonal(const std::vector<M3>& L, const std::vector<M3>& D, const std::vector<M3>& U,
                                    std::vector<V3>& r) {
  BlockTridiagonal f;
  f.factor(L.data(), D.data(), U.data(), D.size());
  f.solve(r.data());
}

// The cyclic system: L[0] couples x[0] to x[n-1] and U[n-1] couples x[n-1] to x[0]. The first
// n-1 unknowns are solved for in terms of x[n-1] (one factorization, four right-hand sides), then
// the last row.
inline void solve_cyclic_block_tridiagonal(const std::vector<M3>& L, const std::vector<M3>& D,
                                           const std::vector<M3>& U, std::vector<V3>& r) {
  const std::size_t n = D.size(), m = n - 1;
  BlockTridiagonal f;
  f.factor(L.data(), D.data(), U.data(), m);
  std::vector<V3> p(r.begin(), r.begin() + long(m));
  // Columns of the coupling to x[n-1]: row 0 through L[0], row m-1 through U[m-1].
  std::array<std::vector<V3>, 3> q;
  for (int c = 0; c < 3; ++c) {
    q[std::size_t(c)].assign(m, V3{});
    q[std::size_t(c)][0] = V3{L[0](0, c), L[0](1, c), L[0](2, c)};
    q[std::size_t(c)][m - 1] = q[std::size_t(c)][m - 1] + V3{U[m - 1](0, c), U[m - 1](1, c), U[m - 1](2, c)};
  }
  f.solve(p.data());
  for (auto& column : q) f.solve(column.data());
  // x[k] = p[k] - W[k] x[n-1] with W[k] = [q0[k] q1[k] q2[k]].
  auto W = [&](std::size_t k) { return M3::columns(q[0][k], q[1][k], q[2][k]); };
  const M3 S = D[m] - L[m] * W(m - 1) - U[m] * W(0);
  const V3 last = inverse(S) * (r[m] - L[m] * p[m - 1] - U[m] * p[0]);
  for (std::size_t k = 0; k < m; ++k) r[k] = p[k] - W(k) * last;
  r[m] = last;
}

}  // namespace meshloom::internal
