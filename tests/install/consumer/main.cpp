// A program that knows vigil only through its installed package.
#include <cmath>
#include <cstdio>
#include <vigil/bernstein/bounds.hpp>

int main() {
  using vigil::bernstein::Curve1d;
  Curve1d::ControlPoints c(1, 3);
  c << 1.0, -1.0, 1.0;  // minimum 0 at the middle of [2, 4]
  const Curve1d f(c, 2.0, 4.0);
  const auto m = vigil::bernstein::minimum(f);
  std::printf("min %.12f at t=%.6f\n", m.upper, m.time);
  return (m.bounded() && std::abs(m.upper) < 1e-8 && std::abs(m.time - 3.0) < 1e-4) ? 0 : 1;
}
