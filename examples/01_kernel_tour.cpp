// A tour of the certified Bernstein kernel on a small planar encounter: two UAV paths, their
// speeds and turn rates, and the certified bounds that the planner relies on.
//
// Build and run: make demo   (or: build/examples/vigil_example_01_kernel_tour)
#include <cmath>
#include <cstdio>

#include "vigil/bernstein/bounds.hpp"
#include "vigil/bernstein/curve.hpp"
#include "vigil/bernstein/rational.hpp"

using namespace vigil::bernstein;

int main() {
  // UAV A flies a degree-5 Bézier curve on [10, 40] s (positions in metres).
  Curve<2, 5>::ControlPoints pa;
  pa << 0, 20, 45, 60, 80, 100,  //
      0, 5, 30, 30, 10, 0;
  const Curve<2, 5> a(pa, 10.0, 40.0);

  // Speed² = ‖ṗ‖² is a degree-8 polynomial; its certified extrema bound the speed for every t.
  const auto v = a.derivative();
  const auto speed2 = squared_norm(v);
  const Extremum vmin = minimum(speed2), vmax = maximum(speed2);
  std::printf("UAV A on [%.0f, %.0f] s, degree %d\n", a.t0(), a.tf(), a.degree());
  std::printf("  speed  in [%.6f, %.6f] m/s (certified: min at t=%.3f s, max at t=%.3f s)\n",
              std::sqrt(vmin.lower), std::sqrt(vmax.upper), vmin.time, vmax.time);

  // Turn rate ω = (ṗ × p̈)/‖ṗ‖² is a rational Bernstein polynomial (Eq. 16, Property A.5).
  const auto acc = v.derivative();
  const auto omega = RationalCurve<1>::ratio(*cross(v, acc), speed2);
  const Extremum wmin = minimum(omega), wmax = maximum(omega);
  std::printf("  turn rate in [%.6f, %.6f] rad/s (weights positive: %s)\n", wmin.lower, wmax.upper,
              omega.weights_positive() ? "yes" : "no");

  // The quadratic form of the turn-rate bound used by the planner: |ṗ × p̈| ≤ ω_max ‖ṗ‖².
  const double omega_max = 0.6;
  const auto slack = difference(omega_max * speed2.elevate_to(8), *cross(v, acc)).value();
  const BoundCheck ok = certify_at_least(slack, 0.0);
  std::printf("  ω_max‖ṗ‖² − ṗ×p̈ ≥ 0 for all t: %s (margin %.4g)\n", to_string(ok.verdict),
              ok.margin);

  // A second UAV on an overlapping interval: the separation polynomial ‖a − b‖² at equal times.
  Curve<2>::ControlPoints pb(2, 4);
  pb << 100, 60, 30, 0,  //
      40, 20, 25, 10;
  const Curve<2> b(pb, 20.0, 50.0);
  const auto gap = difference(a, b);  // time-aligned on [20, 40] s
  const Extremum sep = minimum(squared_norm(*gap));
  std::printf("UAV B on [%.0f, %.0f] s; common interval [%.0f, %.0f] s\n", b.t0(), b.tf(),
              gap->t0(), gap->tf());
  std::printf("  separation >= %.6f m, closest at t = %.4f s (certified interval width %.2e m²)\n",
              std::sqrt(std::max(sep.lower, 0.0)), sep.time, sep.width());
  std::printf("  B(t) at closest approach: (%.3f, %.3f) m\n", b(sep.time)(0), b(sep.time)(1));
  return vmin.bounded() && vmax.bounded() && sep.bounded() ? 0 : 1;
}
