#pragma once
/// \file
/// The post-solve certificate: every constraint of a trajectory piece checked for every instant
/// with the kernel's certified extrema and distances (never by sampling). The same function
/// certifies a plan after a solve, re-checks a broadcast trajectory, and scores a flown mission.

#include <optional>
#include <string>
#include <vector>

#include "vigil/bernstein/bounds.hpp"
#include "vigil/problems/state.hpp"
#include "vigil/problems/trajectory_problem.hpp"

namespace vigil::problems {

/// What a piece must satisfy.
struct CertificateSpec {
  Limits limits;
  /// E[p_T] over (at least) the piece's interval, for the no-fly zone (and the camera).
  std::optional<Curve2d> target;
  double no_fly_radius = 0.0;  ///< R_T, m (0: no no-fly check)
  /// β, rad: when set, the target must stay inside the camera cone for every t.
  std::optional<double> camera_half_angle;
  std::vector<Broadcast> others;
  /// Tolerance of the certified searches (units of the checked polynomials). Default 1e-9.
  double tolerance = 1e-9;
};

/// One certified quantity.
struct Check {
  ConstraintKind kind = ConstraintKind::kSpeedMin;
  int other = -1;  ///< index into CertificateSpec::others for kSeparation
  bernstein::Verdict verdict = bernstein::Verdict::kUndecided;
  /// Certified worst value in natural units: min speed (m/s), max speed (m/s), max |ω| (rad/s),
  /// min distance (m), max line-of-sight angle (rad). For a minimum it is a certified lower bound,
  /// for a maximum a certified upper bound.
  double worst = 0.0;
  double limit = 0.0;   ///< the bound it is compared with, same units
  double margin = 0.0;  ///< certified distance to the bound (≥ 0 when satisfied), same units
  double time = 0.0;    ///< s, where the worst value was found
  std::string note;     ///< why undecided or violated, when it is
};

struct Certificate {
  bool holds = false;  ///< every check satisfied
  std::vector<Check> checks;
  double wall_time = 0.0;  ///< s spent certifying
  /// The check with the smallest margin (nullptr when there is none).
  const Check* tightest() const;
  /// One line per failing check (empty when it holds).
  std::string failures() const;
};

/// Certifies `p` against `spec` (see the file comment). Never throws for a finite curve.
Certificate certify(const Curve2d& p, const CertificateSpec& spec);

}  // namespace vigil::problems
