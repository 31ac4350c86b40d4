#include "vigil/bernstein/gjk.hpp"

#include <cmath>

#include "vigil/bernstein/curve.hpp"

namespace vigil::bernstein {

namespace {

constexpr double kEps = std::numeric_limits<double>::epsilon();
/// A triangle (tetrahedron) whose Gram determinant is below this fraction of the product of its
/// squared edge lengths is treated as degenerate: its closest point is taken on its best face.
constexpr double kDegenerate = 1e-12;

template <int Dim>
using Vec = Eigen::Matrix<double, Dim, 1>;

template <int Dim>
struct Simplex {
  std::array<Vec<Dim>, Dim + 1> w;
  std::array<int, Dim + 1> ia{};
  std::array<int, Dim + 1> ib{};
  std::array<double, Dim + 1> lambda{};
  int size = 0;
};

/// A candidate closest point on a face of a simplex: vertices idx[0..n) with weights lam.
template <int Dim>
struct Face {
  int n = 0;
  std::array<int, 4> idx{};
  std::array<double, 4> lam{};
  Vec<Dim> v;
  double vv = 0.0;
};

template <int Dim>
Face<Dim> on_vertex(const Simplex<Dim>& s, int i) {
  Face<Dim> f;
  f.n = 1;
  f.idx[0] = i;
  f.lam[0] = 1.0;
  f.v = s.w[i];
  f.vv = f.v.squaredNorm();
  return f;
}

template <int Dim>
Face<Dim> on_segment(const Simplex<Dim>& s, int i, int j) {
  const Vec<Dim> ab = s.w[j] - s.w[i];
  const double den = ab.squaredNorm();
  const double num = -s.w[i].dot(ab);
  if (!(den > 0.0) || num <= 0.0) return on_vertex(s, i);
  if (num >= den) return on_vertex(s, j);
  const double t = num / den;
  Face<Dim> f;
  f.n = 2;
  f.idx = {i, j, 0, 0};
  f.lam = {1.0 - t, t, 0.0, 0.0};
  f.v = (1.0 - t) * s.w[i] + t * s.w[j];
  f.vv = f.v.squaredNorm();
  return f;
}

template <int Dim>
const Face<Dim>& nearer(const Face<Dim>& x, const Face<Dim>& y) {
  return y.vv < x.vv ? y : x;
}

/// Closest point of triangle (i, j, k) to the origin, by Voronoi regions of the vertices and edges
/// (the classical region test); a degenerate triangle gives its best edge.
template <int Dim>
Face<Dim> on_triangle(const Simplex<Dim>& s, int i, int j, int k) {
  const Vec<Dim>& a = s.w[i];
  const Vec<Dim>& b = s.w[j];
  const Vec<Dim>& c = s.w[k];
  const Vec<Dim> ab = b - a;
  const Vec<Dim> ac = c - a;
  const double ab2 = ab.squaredNorm(), ac2 = ac.squaredNorm(), abac = ab.dot(ac);
  const double gram = ab2 * ac2 - abac * abac;
  if (!(gram > kDegenerate * ab2 * ac2)) {
    return nearer(nearer(on_segment(s, i, j), on_segment(s, i, k)), on_segment(s, j, k));
  }
  const double d1 = -ab.dot(a), d2 = -ac.dot(a);
  if (d1 <= 0.0 && d2 <= 0.0) return on_vertex(s, i);
  const double d3 = -ab.dot(b), d4 = -ac.dot(b);
  if (d3 >= 0.0 && d4 <= d3) return on_vertex(s, j);
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0) return on_segment(s, i, j);
  const double d5 = -ab.dot(c), d6 = -ac.dot(c);
  if (d6 >= 0.0 && d5 <= d6) return on_vertex(s, k);
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0) return on_segment(s, i, k);
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0.0 && d4 - d3 >= 0.0 && d5 - d6 >= 0.0) return on_segment(s, j, k);
  const double denom = va + vb + vc;
  if (!(denom > 0.0) || va < 0.0 || vb < 0.0 || vc < 0.0) {
    // Inconsistent region signs (rounding near an edge): take the best edge.
    return nearer(nearer(on_segment(s, i, j), on_segment(s, i, k)), on_segment(s, j, k));
  }
  Face<Dim> f;
  f.n = 3;
  f.idx = {i, j, k, 0};
  f.lam = {va / denom, vb / denom, vc / denom, 0.0};
  f.v = f.lam[0] * a + f.lam[1] * b + f.lam[2] * c;
  f.vv = f.v.squaredNorm();
  return f;
}

Vec<3> cross(const Vec<3>& x, const Vec<3>& y) {
  return Vec<3>(x[1] * y[2] - x[2] * y[1], x[2] * y[0] - x[0] * y[2], x[0] * y[1] - x[1] * y[0]);
}

/// Closest point of the tetrahedron (0, 1, 2, 3) to the origin (3-D only): the origin itself when
/// its barycentric coordinates are all ≥ 0, else the best face visible from the origin.
Face<3> on_tetrahedron(const Simplex<3>& s) {
  const Vec<3>& a = s.w[0];
  const Vec<3> ab = s.w[1] - a, ac = s.w[2] - a, ad = s.w[3] - a;
  const Vec<3> acxad = cross(ac, ad);
  const double det = ab.dot(acxad);
  const double scale2 = ab.squaredNorm() * ac.squaredNorm() * ad.squaredNorm();
  static constexpr int kOpposite[4][3] = {{1, 2, 3}, {0, 2, 3}, {0, 1, 3}, {0, 1, 2}};
  double lam[4] = {-1.0, -1.0, -1.0, -1.0};  // degenerate: every face is a candidate
  if (det * det > kDegenerate * scale2) {
    lam[1] = -a.dot(acxad) / det;
    lam[2] = ab.dot(cross(-a, ad)) / det;
    lam[3] = ab.dot(cross(ac, -a)) / det;
    lam[0] = 1.0 - lam[1] - lam[2] - lam[3];
    if (lam[0] >= 0.0 && lam[1] >= 0.0 && lam[2] >= 0.0 && lam[3] >= 0.0) {
      Face<3> f;
      f.n = 4;
      f.idx = {0, 1, 2, 3};
      for (int q = 0; q < 4; ++q) f.lam[q] = lam[q];
      f.v = lam[0] * s.w[0] + lam[1] * s.w[1] + lam[2] * s.w[2] + lam[3] * s.w[3];
      f.vv = f.v.squaredNorm();
      return f;
    }
  }
  Face<3> best;
  best.vv = std::numeric_limits<double>::infinity();
  for (int q = 0; q < 4; ++q) {
    if (lam[q] >= 0.0) continue;
    const Face<3> f = on_triangle(s, kOpposite[q][0], kOpposite[q][1], kOpposite[q][2]);
    if (f.vv < best.vv) best = f;
  }
  return best;
}

template <int Dim>
Face<Dim> closest(const Simplex<Dim>& s) {
  switch (s.size) {
    case 1:
      return on_vertex(s, 0);
    case 2:
      return on_segment(s, 0, 1);
    case 3:
      return on_triangle(s, 0, 1, 2);
    default:
      if constexpr (Dim == 3) {
        return on_tetrahedron(s);
      } else {
        return on_triangle(s, 0, 1, 2);
      }
  }
}

/// The simplex reduced to the face f (weights set).
template <int Dim>
Simplex<Dim> reduce(const Simplex<Dim>& s, const Face<Dim>& f) {
  Simplex<Dim> r;
  double total = 0.0;
  for (int q = 0; q < f.n; ++q) {
    const double l = f.lam[q] > 0.0 ? f.lam[q] : 0.0;
    if (!(l > 0.0) && f.n > 1) continue;
    r.w[r.size] = s.w[f.idx[q]];
    r.ia[r.size] = s.ia[f.idx[q]];
    r.ib[r.size] = s.ib[f.idx[q]];
    r.lambda[r.size] = l;
    total += l;
    ++r.size;
  }
  if (r.size == 0) {  // all weights rounded to zero: keep the first vertex
    r.w[0] = s.w[f.idx[0]];
    r.ia[0] = s.ia[f.idx[0]];
    r.ib[0] = s.ib[f.idx[0]];
    r.lambda[0] = 1.0;
    r.size = 1;
    total = 1.0;
  }
  for (int q = 0; q < r.size; ++q) r.lambda[q] /= total;
  return r;
}

// Coordinates are taken relative to an origin c (the first point of A), so that the rounding of
// the dot products is relative to the extent of the sets, not to their distance from 0.

template <int Dim>
inline double dot_at(const double* p, int k, const Vec<Dim>& d, const Vec<Dim>& c) {
  double s = 0.0;
  for (int i = 0; i < Dim; ++i) s += (p[k * Dim + i] - c[i]) * d[i];
  return s;
}

/// Index of the point of p (n points) minimising (p − c)·d.
template <int Dim>
inline int argmin_dot(const double* p, int n, const Vec<Dim>& d, const Vec<Dim>& c) {
  int bi = 0;
  double best = dot_at<Dim>(p, 0, d, c);
  for (int k = 1; k < n; ++k) {
    const double x = dot_at<Dim>(p, k, d, c);
    if (x < best) {
      best = x;
      bi = k;
    }
  }
  return bi;
}

template <int Dim>
inline int argmax_dot(const double* p, int n, const Vec<Dim>& d, const Vec<Dim>& c) {
  int bi = 0;
  double best = dot_at<Dim>(p, 0, d, c);
  for (int k = 1; k < n; ++k) {
    const double x = dot_at<Dim>(p, k, d, c);
    if (x > best) {
      best = x;
      bi = k;
    }
  }
  return bi;
}

template <int Dim>
Vec<Dim> point(const double* p, int k, const Vec<Dim>& c) {
  return Eigen::Map<const Vec<Dim>>(p + k * Dim) - c;
}

/// An upper bound √Dim · max_k,i |p_k,i − c_i| of max_k ‖p_k − c‖, or +∞ / NaN when a coordinate
/// is not finite.
template <int Dim>
double max_norm(const double* p, int n, const Vec<Dim>& c) {
  double m = 0.0, sum = 0.0;
  for (int k = 0; k < n; ++k)
    for (int i = 0; i < Dim; ++i) {
      const double x = std::abs(p[k * Dim + i] - c[i]);
      m = std::max(m, x);
      sum += x;  // carries NaN and ∞, which std::max would drop
    }
  return std::isfinite(sum) ? std::sqrt(static_cast<double>(Dim)) * m : sum;
}

/// Shortest round-trip text of v, for messages.
constexpr auto num = &vigil::bernstein::detail::format_number;

}  // namespace

std::optional<std::string> GjkOptions::validate() const {
  if (!(abs_tolerance >= 0.0) || !std::isfinite(abs_tolerance))
    return "GjkOptions.abs_tolerance = " + num(abs_tolerance) + " must be finite and >= 0";
  if (!(rel_tolerance >= 0.0) || !std::isfinite(rel_tolerance))
    return "GjkOptions.rel_tolerance = " + num(rel_tolerance) + " must be finite and >= 0";
  if (max_iterations < 1)
    return "GjkOptions.max_iterations = " + std::to_string(max_iterations) + " must be >= 1";
  if (std::isnan(stop_above)) return "GjkOptions.stop_above is NaN; use +inf to disable it";
  if (std::isnan(stop_below)) return "GjkOptions.stop_below is NaN; use -inf to disable it";
  return std::nullopt;
}

const char* to_string(GjkStatus s) {
  switch (s) {
    case GjkStatus::kConverged:
      return "converged";
    case GjkStatus::kStalled:
      return "stalled";
    case GjkStatus::kStoppedAbove:
      return "stopped_above";
    case GjkStatus::kStoppedBelow:
      return "stopped_below";
    case GjkStatus::kMaxIterations:
      return "max_iterations";
    case GjkStatus::kInvalidInput:
      return "invalid_input";
  }
  return "unknown";
}

template <int Dim>
GjkResult<Dim> gjk_distance(const double* a, int na, const double* b, int nb,
                            const GjkOptions& options, const double* initial_direction) {
  static_assert(Dim == 2 || Dim == 3, "gjk_distance is implemented for Dim = 2 and 3");
  GjkResult<Dim> out;
  if (a == nullptr || b == nullptr || na < 1 || nb < 1) return out;
  if (!(options.abs_tolerance >= 0.0) || !(options.rel_tolerance >= 0.0) ||
      options.max_iterations < 1 || std::isnan(options.stop_above) ||
      std::isnan(options.stop_below))
    return out;
  const Vec<Dim> c = Eigen::Map<const Vec<Dim>>(a);
  const double ra = max_norm<Dim>(a, na, c), rb = max_norm<Dim>(b, nb, c);
  if (!std::isfinite(ra) || !std::isfinite(rb) || !c.allFinite()) return out;
  // Dot products of length Dim, one subtraction, the convex combinations of the closest points
  // and the normalisation: a few Dim·ε relative to the largest point norms.
  out.rounding = 2.0 * (Dim + 6) * kEps * (ra + rb);

  Simplex<Dim> s;
  Vec<Dim> v;
  double lower = 0.0;  // best duality bound found, before the rounding allowance
  GjkStatus status = GjkStatus::kMaxIterations;

  auto support = [&](const Vec<Dim>& dir, int& i, int& j) -> Vec<Dim> {
    i = argmin_dot<Dim>(a, na, dir, c);
    j = argmax_dot<Dim>(b, nb, dir, c);
    return point<Dim>(a, i, c) - point<Dim>(b, j, c);
  };

  // Start: the support point opposite to the initial direction, or the first pair.
  {
    Vec<Dim> d = Vec<Dim>::Zero();
    if (initial_direction) d = Eigen::Map<const Vec<Dim>>(initial_direction);
    int i = 0, j = 0;
    Vec<Dim> w;
    const double dn = d.norm();
    if (dn > 0.0 && std::isfinite(dn)) {
      w = support(d, i, j);
      lower = std::max(lower, d.dot(w) / dn);
      out.iterations = 1;
    } else {
      w = point<Dim>(a, 0, c) - point<Dim>(b, 0, c);
    }
    s.w[0] = w;
    s.ia[0] = i;
    s.ib[0] = j;
    s.lambda[0] = 1.0;
    s.size = 1;
    v = w;
  }

  const double tiny2 = options.abs_tolerance * options.abs_tolerance;
  while (true) {
    const double vv = v.squaredNorm();
    if (vv <= tiny2 || !(vv > 0.0)) {
      out.overlap = true;
      status = GjkStatus::kConverged;
      break;
    }
    const double vn = std::sqrt(vv);
    if (vn + out.rounding <= options.stop_below) {
      status = GjkStatus::kStoppedBelow;
      break;
    }
    if (lower - out.rounding >= options.stop_above) {
      status = GjkStatus::kStoppedAbove;
      break;
    }
    if (out.iterations >= options.max_iterations) {
      status = GjkStatus::kMaxIterations;
      break;
    }
    int i, j;
    const Vec<Dim> w = support(v, i, j);
    ++out.iterations;
    lower = std::max(lower, v.dot(w) / vn);
    if (lower - out.rounding >= options.stop_above) {
      status = GjkStatus::kStoppedAbove;
      break;
    }
    if (vn - lower <= std::max(options.abs_tolerance, options.rel_tolerance * vn)) {
      status = GjkStatus::kConverged;
      break;
    }
    bool present = false;
    for (int q = 0; q < s.size; ++q) present = present || (s.ia[q] == i && s.ib[q] == j);
    if (present || s.size > Dim) {
      status = GjkStatus::kStalled;
      break;
    }
    Simplex<Dim> grown = s;
    grown.w[grown.size] = w;
    grown.ia[grown.size] = i;
    grown.ib[grown.size] = j;
    ++grown.size;
    const Face<Dim> f = closest(grown);
    if (!(f.vv < vv)) {  // no decrease: floating-point resolution reached
      status = GjkStatus::kStalled;
      break;
    }
    s = reduce(grown, f);
    v = f.v;
    if (s.size == Dim + 1) {  // full simplex containing the origin
      out.overlap = true;
      status = GjkStatus::kConverged;
      break;
    }
  }

  // Closest points as convex combinations of the inputs (the upper-bound certificate).
  Vec<Dim> pa = Vec<Dim>::Zero(), pb = Vec<Dim>::Zero();
  for (int q = 0; q < s.size; ++q) {
    pa += s.lambda[q] * point<Dim>(a, s.ia[q], c);
    pb += s.lambda[q] * point<Dim>(b, s.ib[q], c);
    out.index_a[q] = s.ia[q];
    out.index_b[q] = s.ib[q];
    out.weight[q] = s.lambda[q];
  }
  out.simplex_size = s.size;
  out.direction = pa - pb;
  out.point_a = pa + c;
  out.point_b = pb + c;
  out.upper = out.direction.norm() + out.rounding;
  out.lower = std::max(0.0, std::min(lower - out.rounding, out.upper));
  if (out.upper <= options.abs_tolerance + out.rounding) out.overlap = true;
  out.status = status;
  return out;
}

template GjkResult<2> gjk_distance<2>(const double*, int, const double*, int, const GjkOptions&,
                                      const double*);
template GjkResult<3> gjk_distance<3>(const double*, int, const double*, int, const GjkOptions&,
                                      const double*);

}  // namespace vigil::bernstein
