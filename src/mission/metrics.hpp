#pragma once
// Internal to src/mission: the mission's metrics from its flown pieces.
#include "vigil/mission/mission.hpp"

namespace vigil::mission {

/// Every Metrics field that follows from the flown pieces, the solves and the true target
/// (coverage, view fraction, line-of-sight error, the audit's certified extremes, solve times).
/// plans, replans, fallbacks and the wall times are the simulator's to fill in.
Metrics compute_metrics(const MissionResult& result, const target::TargetMotion& motion);

}  // namespace vigil::mission
