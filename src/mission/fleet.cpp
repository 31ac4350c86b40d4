// The hand-off schedule and the fleet board.
#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "vigil/mission/mission.hpp"

namespace vigil::mission {

Schedule::Schedule(int uavs, double first_start, double window, double duration)
    : uavs_(uavs), first_start_(first_start), window_(window), duration_(duration) {
  if (uavs < 1 || !(window > 0.0)) throw std::invalid_argument("Schedule: uavs >= 1, window > 0");
  slots_ =
      duration > first_start ? static_cast<int>(std::ceil((duration - first_start) / window)) : 0;
}

int Schedule::next_slot(int uav, int from_slot) const {
  // The slots of UAV i are i, i + m, i + 2m, …; the schedule continues past the mission's end
  // (a UAV still flies towards a window that would start after T).
  const int k = std::max(from_slot, 0);
  const int r = ((uav - k) % uavs_ + uavs_) % uavs_;
  return k + r;
}

const char* to_string(PieceKind k) {
  switch (k) {
    case PieceKind::kFlight:
      return "flight";
    case PieceKind::kMonitoring:
      return "monitoring";
    case PieceKind::kFallback:
      return "fallback";
  }
  return "unknown";
}

FleetBoard::FleetBoard(int uavs) : entries_(static_cast<size_t>(uavs)) {}

void FleetBoard::publish(int uav, const Curve2d& piece) {
  auto& e = entries_.at(static_cast<size_t>(uav));
  const double t = piece.t0();
  // The new piece replaces whatever this UAV had broadcast from t on.
  std::erase_if(e, [t](const Entry& x) { return x.from >= t; });
  for (Entry& x : e) x.to = std::min(x.to, t);
  e.push_back({t, piece.tf(), piece});
}

std::vector<problems::Broadcast> FleetBoard::others(int self, double a, double b,
                                                    double continuation) const {
  std::vector<problems::Broadcast> out;
  for (size_t j = 0; j < entries_.size(); ++j) {
    if (static_cast<int>(j) == self) continue;
    for (const Entry& x : entries_[j]) {
      const double lo = std::max(x.from, a), hi = std::min(x.to, b);
      if (lo < hi) out.push_back({static_cast<int>(j), x.curve.restrict(lo, hi)});
    }
    if (!(continuation > 0.0) || entries_[j].empty()) continue;
    const Entry& last = entries_[j].back();
    const double lo = std::max(last.to, a), hi = std::min(last.to + continuation, b);
    if (!(lo < hi)) continue;
    // The next piece starts with the last one's end position, velocity and acceleration: their
    // Taylor polynomial p + v τ + a τ²/2 (a quadratic Bézier on [te, te + H]) is where it goes
    // first, whatever it is planned to do.
    const auto st = problems::UavState::on(last.curve, last.to);
    const double h = continuation;
    Curve2d::ControlPoints cp(2, 3);
    cp.col(0) = st.position;
    cp.col(1) = st.position + 0.5 * h * st.velocity;
    cp.col(2) = st.position + h * st.velocity + 0.5 * h * h * st.acceleration;
    out.push_back({static_cast<int>(j), Curve2d(cp, last.to, last.to + h).restrict(lo, hi)});
  }
  return out;
}

}  // namespace vigil::mission
