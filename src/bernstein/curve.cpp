#include "vigil/bernstein/curve.hpp"

#include <cmath>
#include <sstream>

namespace vigil::bernstein::detail {

void throw_invalid(const std::string& message) {
  throw std::invalid_argument(message);
}

namespace {
std::string fmt(double v) {
  std::ostringstream os;
  os.precision(17);
  os << v;
  return os.str();
}
}  // namespace

void check_interval(double t0, double tf, const char* who) {
  if (!std::isfinite(t0) || !std::isfinite(tf) || !(tf > t0)) {
    throw_invalid(std::string(who) + ": interval [t0, tf] = [" + fmt(t0) + ", " + fmt(tf) +
                  "] s must be finite with tf > t0 (a zero-length or reversed interval has no "
                  "Bernstein basis)");
  }
}

void check_control_points(const double* data, int count, int dim, const char* who) {
  for (int k = 0; k < count; ++k)
    for (int d = 0; d < dim; ++d)
      if (!std::isfinite(data[k * dim + d])) {
        throw_invalid(std::string(who) + ": control point " + std::to_string(k) + " coordinate " +
                      std::to_string(d) + " is " + fmt(data[k * dim + d]) +
                      "; control points must be finite");
      }
}

}  // namespace vigil::bernstein::detail
