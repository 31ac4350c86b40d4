// NloptSlsqp when vigil is built without NLopt: every solve reports kBackendUnavailable.
// (With NLopt, src/solver/backends/nlopt/nlopt_slsqp.cpp provides the real implementation.)
#ifndef VIGIL_HAVE_NLOPT

#include "vigil/solver/nlopt_slsqp.hpp"

namespace vigil::solver {

struct NloptSlsqp::Workspace {};

NloptSlsqp::NloptSlsqp(Options options) : options_(options) {}
NloptSlsqp::~NloptSlsqp() = default;
NloptSlsqp::NloptSlsqp(NloptSlsqp&&) noexcept = default;
NloptSlsqp& NloptSlsqp::operator=(NloptSlsqp&&) noexcept = default;
bool NloptSlsqp::available() {
  return false;
}

void NloptSlsqp::solve(Problem&, const ConstVectorRef& x0, const Multipliers*, Result& result) {
  result = Result{};
  result.x = x0;
  result.status = Status::kBackendUnavailable;
  result.message = "vigil was built without NLopt (install libnlopt-cxx-dev and reconfigure)";
}

}  // namespace vigil::solver

#endif  // VIGIL_HAVE_NLOPT
