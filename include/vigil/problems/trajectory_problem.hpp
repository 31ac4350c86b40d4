#pragma once
/// \file
/// The flight and monitoring trajectory problems of the paper (Problems 3.1 and 3.2, transcribed
/// as in Sect. 3.2) as small dense NLPs behind vigil's solver interface.
///
/// Transcription. The trajectory is a 2-D Bernstein polynomial of degree n on [t0, tf] (Eq. 13).
/// The first three control points are fixed by the start state (position, velocity and
/// acceleration, hence speed, heading and turn rate of Eq. 19 — and a replan continues the flown
/// piece exactly, C²). A flight also fixes its end: the last two control points put the UAV on the
/// outer circle at the entry angle α, facing the predicted target at the monitoring speed, and the
/// third-last is constrained to a line so that the end turn rate equals the line-of-sight rate.
/// The remaining control points are the decision vector x.
///
/// Constraints (Eqs. 20–23, and the camera cone of the monitoring problem) are imposed on the
/// Bernstein coefficients of polynomials that are quadratic in x, each on `pieces` equal
/// sub-intervals (de Casteljau subdivision) to reduce the conservatism of the convex hull:
///   speed      v_min² ≤ ‖ṗ‖² ≤ v_max²                      (degree 2n−2)
///   turn rate  −ω_max‖ṗ‖² ≤ ṗ × p̈ ≤ ω_max‖ṗ‖²             (degree 2n−2; no ratio)
///   no-fly     ‖p − E[p_T]‖² ≥ R_T²                          (Eq. 23)
///   separation ‖p − p_j‖² ≥ D_s² for every broadcast p_j overlapping in time (Eq. 22)
///   camera     |d × ṗ| ≤ tan β · (d · ṗ), d = E[p_T] − p    (monitoring only; implies d·ṗ ≥ 0)
///   end        ‖p(tf) − E[p_T](tf)‖² ≥ R_e²                 (monitoring with end_clearance > 0)
/// Coefficients that do not depend on x (fixed by the boundary conditions) are not passed to the
/// solver; if one of them is negative the problem is infeasible from its start state, which
/// `start_violations()` reports.
///
/// Costs. Flight: the acceleration energy ∫‖p̈‖² dt (the ends are hard, so this only chooses the
/// smoothest feasible path; it is quadratic, hence well-posed). Monitoring: Eq. 18's misalignment
/// ∫ (d × ṗ)² dt normalised by (R_O v_m)², plus a speed regulariser ∫ (‖ṗ‖² − v_m²)² dt / v_m⁴ and
/// a small acceleration energy, with the camera cone as a hard constraint (so facing away is
/// infeasible, not free).

#include <optional>
#include <string>
#include <vector>

#include "vigil/bernstein/curve.hpp"
#include "vigil/problems/quadratic.hpp"
#include "vigil/problems/state.hpp"
#include "vigil/solver/nlp.hpp"

namespace vigil::problems {

using bernstein::Curve2d;

/// Formulation choices shared by both problems.
struct FormulationOptions {
  /// Degree n of each trajectory piece (≥ 6 for a flight: 3 start + 3 end control points and at
  /// least one free). Default 10: the flight then has 10 free scalars, the monitoring piece 16.
  int degree = 10;
  /// Equal sub-intervals on which each constraint's coefficients are imposed (≥ 1). More pieces:
  /// less conservatism, more constraints. Default 4.
  int pieces = 4;
  /// Graded ends of the speed and turn-rate constraints (0 to 8): the first and the last
  /// of the `pieces` sub-intervals are each split this many times towards the end they touch
  /// (lengths L/2^g, L/2^g, L/2^(g−1), …, L/2). Next to a fixed end the hull is conservative
  /// where the free control points can do least; shorter sub-intervals there bring the imposed
  /// coefficients closer to the curve. Default 0.
  int end_grading = 0;
  /// Sub-intervals of the clearance constraints (no-fly zone, separation), ≥ 1. Distances to
  /// fast-moving curves are where the hull is most conservative: with 8 instead of 4 the median
  /// certified separation of a tight constraint fell from 2.8 to 1.6 m (D_s = 1 m), at 25 % more
  /// solve time (bench/bench_planner.cpp, before the clearance rescaling). Default 4.
  int clearance_pieces = 4;
  /// Safety back-off: every bound is tightened by this fraction (≥ 0, < 0.1) of its scale so that
  /// a solution accurate to the solver's constraint tolerance still certifies. Default 1e-6.
  double backoff = 1e-6;
  /// Constraint screening, m (≥ 0; infinity disables all screening): a no-fly zone or another
  /// UAV whose coefficient bound puts the start guess more than this far beyond its radius on one
  /// of the `clearance_pieces` sub-intervals is left out of the solve on that sub-interval, and so
  /// is a speed bound the start guess keeps clear of (speed
  /// ≥ 1.5 v_min, ≤ 0.8 v_max). solve() re-enables any such group the solution violates and
  /// solves again, so the result satisfies every constraint either way; screening only saves the
  /// work of constraints that stay inactive. Default 15 m.
  double screening_margin = 15.0;
  /// End viability of a monitoring piece, s (≥ 0; 0: off): the speed extrapolated from tf with
  /// the end acceleration, ‖ṗ(tf) + p̈(tf) τ‖ for τ ∈ [0, H], must stay within [v_min, v_max]
  /// (its Bernstein coefficients, so for every τ). The next flight starts with this velocity and
  /// acceleration: a piece that ends at a speed bound still moving towards it, or braking or
  /// speeding up harder than a piece of this degree can undo, leaves it no feasible start. (A
  /// flight ends at v_m without tangential acceleration.) Default 0.5 s.
  double end_speed_horizon = 0.5;

  std::optional<std::string> validate() const;
};

/// What the solver sees of another UAV: its broadcast trajectory piece.
struct Broadcast {
  int uav = -1;
  Curve2d trajectory;
};

/// Problem 3.1: from `start` (at start.time = t0) to the outer circle at tf.
struct FlightSpec {
  UavState start;
  double tf = 0.0;           ///< hand-off time t_j, s (> t0)
  Curve2d target;            ///< E[p_T(t0, t)], must cover [t0, tf]
  double entry_angle = 0.0;  ///< α_r, rad: the UAV ends at E − R_O (cos α, sin α), heading α
  double outer_radius = 75.0;     ///< R_O, m
  double no_fly_radius = 5.0;     ///< R_T, m
  double monitoring_speed = 3.0;  ///< v_m, m/s: the speed at the hand-off
  Limits limits;
  std::vector<Broadcast> others;

  std::optional<std::string> validate() const;
};

/// Problem 3.2: keep the target in view from `start` until tf = t_j + T_Δ.
struct MonitoringSpec {
  UavState start;
  double tf = 0.0;                    ///< end of the monitoring window, s
  Curve2d target;                     ///< E[p_T(t0, t)], must cover [t0, tf]
  double camera_half_angle = 0.1745;  ///< β, rad, in (0, π/2)
  double outer_radius = 75.0;         ///< R_O, m (normalises the line-of-sight cost)
  double no_fly_radius = 5.0;         ///< R_T, m
  double monitoring_speed = 3.0;      ///< v_m, m/s (speed regulariser)
  Limits limits;
  std::vector<Broadcast> others;
  /// false: no camera constraint and no line-of-sight cost — a piece that only has to be safe
  /// (the planner's fallback).
  bool keep_in_view = true;
  /// m, ≥ 0: the piece ends at least this far from E[p_T(tf)] (0: no such condition). A piece
  /// that ends next to the no-fly zone heading at the target leaves the next piece no way to turn
  /// away in time; this keeps room for it (the mission sets it from the turn radius).
  double end_clearance = 0.0;
  /// Cost weights: line of sight (Eq. 18, normalised), speed regulariser, acceleration energy.
  double weight_line_of_sight = 1.0;
  double weight_speed = 0.1;
  double weight_acceleration = 0.01;

  std::optional<std::string> validate() const;
};

enum class ConstraintKind {
  kSpeedMin,
  kSpeedMax,
  kTurnRate,
  kNoFly,
  kSeparation,
  kCamera,
  kEndClearance,  ///< monitoring: the end point's distance to E[p_T(tf)] (not a safety bound)
};
inline constexpr int kConstraintKinds = 7;
const char* to_string(ConstraintKind k);
/// "speed_min, no_fly, …": the kinds' names, comma-separated, in order.
std::string to_string(const std::vector<ConstraintKind>& kinds);

/// Whether a piece that ends in `end` leaves the next piece a start it can fly from (C²): the
/// end speed and its first-order extrapolation ‖v‖² + τ v·a, τ ∈ [0, horizon], within
/// [v_min², v_max²]. A piece ending at a bound while still moving towards it, or braking or
/// speeding up hard near one, fails it: the next piece's first speed coefficients are fixed by the
/// start state and would break the bound. Monitoring pieces are held to it in the formulation
/// (FormulationOptions::end_speed_horizon), flights by ending without tangential acceleration;
/// the planner checks it on what it accepts, since an unconverged point can certify without it.
/// Returns the bound that fails (kSpeedMin or kSpeedMax), or nothing when the end is viable.
std::optional<ConstraintKind> end_speed_violation(const UavState& end, const Limits& limits,
                                                  double horizon_s);

/// A contiguous range of the constraint vector and what it stands for.
struct ConstraintBlock {
  ConstraintKind kind;
  int first = 0;
  int count = 0;
  int other = -1;  ///< index into the spec's `others` for kSeparation
};

/// A fixed (x-independent) coefficient that is negative: the start state already violates it.
struct StartViolation {
  ConstraintKind kind;
  int other = -1;
  double value = 0.0;  ///< the (scaled) coefficient, < 0
};

/// An NLP for one trajectory piece (see the file comment). Immutable problem data plus a mutable
/// workspace: evaluation allocates nothing.
class TrajectoryProblem final : public solver::Problem {
 public:
  int num_variables() const override { return nx_; }
  int num_constraints() const override { return constraints_.size(); }

  double objective(const solver::ConstVectorRef& x) override;
  double objective_gradient(const solver::ConstVectorRef& x, solver::VectorRef gradient) override;
  void constraints(const solver::ConstVectorRef& x, solver::VectorRef values) override;
  void constraints_jacobian(const solver::ConstVectorRef& x, solver::VectorRef values,
                            solver::MatrixRef jacobian) override;
  void constraints_jacobian_t(const solver::ConstVectorRef& x, solver::VectorRef values,
                              solver::MatrixRef jacobian_t) override;
  bool lagrangian_hessian(const solver::ConstVectorRef& x, double sigma,
                          const solver::ConstVectorRef& weights_c,
                          const solver::ConstVectorRef& weights_h,
                          solver::MatrixRef hessian) override;

  /// The trajectory whose free control points are x.
  Curve2d trajectory(const Eigen::Ref<const Vector>& x) const;
  /// The decision vector that reproduces `reference`'s free control points; `reference` must be
  /// of this problem's degree and interval.
  Vector decision_from(const Curve2d& reference) const;
  /// The decision vector whose trajectory fits the points (columns) at the given times best in
  /// the least-squares sense.
  /// smoothing > 0 adds smoothing · tr(AᵀA)/tr(Q) times the problem's quadratic cost x̃ᵀQx̃
  /// (a flight's acceleration energy) to the least-squares objective.
  Vector decision_fitting(const Eigen::VectorXd& times, const Eigen::Matrix2Xd& points,
                          double smoothing = 0.0) const;
  /// The same fit for several point sets sampled at the same times (one factorisation).
  std::vector<Vector> decision_fitting(const Eigen::VectorXd& times,
                                       const std::vector<Eigen::Matrix2Xd>& points,
                                       double smoothing = 0.0) const;
  /// A start point: for a flight, the smoothed least-squares fit of the shortest Dubins path
  /// between the fixed start and end poses flown at constant speed; for a monitoring piece, the
  /// fit of a simulated pursuit (steering at the predicted target while the speed relaxes to v_m).
  /// docs/formulation.md says why.
  const Vector& initial_guess() const { return initial_; }
  /// Further start points for retries (possibly empty). A flight offers the same Dubins path
  /// flown with a time warp (slow then fast, fast then slow), so that the UAV passes a crossing
  /// UAV's path at another time; a monitoring piece the same pursuit with its speed relaxing to
  /// 30 % less or more.
  const std::vector<Vector>& alternative_guesses() const { return alternatives_; }

  int degree() const { return degree_; }
  double t0() const { return t0_; }
  double tf() const { return tf_; }
  const std::vector<ConstraintBlock>& blocks() const { return blocks_; }
  /// Every constraint as one family (for diagnostics and tests).
  const QuadraticFamily& constraint_family() const { return constraints_; }
  const std::vector<StartViolation>& start_violations() const { return start_violations_; }

  /// Groups (clearances, speed bounds) currently left out by screening.
  int screened_out() const;
  /// Enables every screened-out group that x violates (some coefficient < 0); returns how many.
  /// The constraint vector then grows (blocks() describes the new layout).
  int enable_violated(const Eigen::Ref<const Vector>& x);
  /// Enables every group.
  void enable_all();

 private:
  friend class ProblemBuilder;
  TrajectoryProblem() = default;
  void finalise();  // screens, then assembles the constraints
  void rebuild();   // constraints_ and blocks_ from the enabled groups
  void screen();    // disables the screenable groups far from the initial guess (no rebuild)

  /// Constraints that are enabled or screened out together.
  struct Group {
    bool screenable = false;  // a clearance (no-fly zone, one other UAV) or a speed bound
    ConstraintKind kind = ConstraintKind::kSpeedMin;
    int other = -1;
    // A clearance piece deferred on its own: the index of its sub-interval [lo, hi] among the
    // clearance's `clearance_pieces`; −1 for the group of a clearance's pieces built at once.
    int piece = -1;
    double threshold = 0.0;  // screened out when every coefficient at the guess is ≥ this
    bool enabled = true;
    QuadraticFamily family;
    std::vector<ConstraintBlock> blocks;  // offsets within family
    // A clearance screened out before its family was built (built when first needed): the
    // other curve q and the radius of ‖p − q‖ ≥ r on [lo, hi].
    bool built = true;
    Curve2d other_curve;
    double radius = 0.0, lo = 0.0, hi = 0.0;
  };
  /// The smallest scaled coefficient of the clearance ‖p − q‖ ≥ r on the sub-interval [lo, hi]
  /// for the curve p: what the clearance family's coefficients there would be at p's decision
  /// vector.
  double clearance_min_coefficient(const Curve2d& p, const Curve2d& q, double radius, double lo,
                                   double hi) const;
  void build_deferred(Group& g);

  struct SquaredTerm {
    QuadraticFamily residual;  // r(x), K functions
    Matrix gram;               // K × K, weight included: cost += rᵀ G r
  };

  int degree_ = 0;
  double t0_ = 0.0, tf_ = 1.0;
  int nx_ = 0;
  AffinePolynomial px_, py_;
  double screening_margin_ = 15.0;
  FormulationOptions formulation_;  // to build deferred groups
  Limits limits_;
  std::vector<Group> groups_;
  QuadraticFamily constraints_;  // the enabled groups, concatenated
  std::vector<ConstraintBlock> blocks_;
  std::vector<StartViolation> start_violations_;
  Matrix quadratic_cost_;  // x̃ᵀ Q x̃, symmetric (nx+1) × (nx+1)
  std::vector<SquaredTerm> squared_;
  Vector initial_;
  std::vector<Vector> alternatives_;

  // workspace
  Vector xt_, qx_, r_, gr_;
  Matrix jr_, gj_;
};

/// Solves `problem` from x0 (optionally warm-started), then, while the result violates a
/// group that screening left out, enables it and solves again from the result.
/// Iterations, evaluations and wall time in `result` are summed over the rounds.
void solve(solver::Solver& solver, TrajectoryProblem& problem, const Eigen::Ref<const Vector>& x0,
           const solver::Multipliers* warm, solver::Result& result);

/// Builds Problem 3.1. Throws std::invalid_argument with the spec's validate() message, or when
/// the target prediction does not cover [t0, tf].
TrajectoryProblem make_flight_problem(const FlightSpec& spec,
                                      const FormulationOptions& options = {});
/// Builds Problem 3.2 (same failure modes).
TrajectoryProblem make_monitoring_problem(const MonitoringSpec& spec,
                                          const FormulationOptions& options = {});

}  // namespace vigil::problems
