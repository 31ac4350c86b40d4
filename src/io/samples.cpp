// samples.csv: the flown mission on a regular time grid, for plots and spreadsheets.
#include "internal.hpp"

namespace vigil::io {

namespace {

/// The piece UAV `pieces` flies at t: the last one whose flown part [flown_from, flown_to]
/// contains t (at a hand-over, the piece that starts there), or nullptr.
const mission::Piece* flown_at(const std::vector<mission::Piece>& pieces, double t) {
  const mission::Piece* found = nullptr;
  for (const auto& p : pieces) {
    if (!(p.flown_to > p.flown_from)) continue;  // planned but never flown
    if (p.flown_from <= t && t <= p.flown_to) found = &p;
  }
  return found;
}

}  // namespace

std::string samples_csv(const mission::MissionResult& result, double period) {
  using detail::num;
  const mission::Scenario& s = result.scenario;
  // Appended cell by cell (GCC 12 warns falsely, -Wrestrict, about "," + std::string).
  std::string out = "t";
  const auto cell = [&out](std::string_view text) {
    out += ',';
    out += text;
  };
  for (std::size_t i = 0; i < result.uavs.size(); ++i) {
    const std::string u = "uav" + std::to_string(i) + "_";
    for (const char* column : {"x", "y", "speed", "heading", "turn_rate", "kind"}) cell(u + column);
  }
  out += ",target_x,target_y\n";

  const target::TargetMotion motion(s.target, s.duration, s.seed);
  for (const double t : detail::sample_times(s.duration, period)) {
    out += num(t);
    for (const auto& pieces : result.uavs) {
      const mission::Piece* p = flown_at(pieces, t);
      if (!p) {
        out += ",,,,,,";
        continue;
      }
      const problems::UavState st = problems::UavState::on(p->trajectory, t);
      for (const double v :
           {st.position.x(), st.position.y(), st.speed(), st.heading(), st.turn_rate()})
        cell(num(v));
      cell(detail::kind_name(p->kind));
    }
    const target::TargetState truth = motion.at(t);
    cell(num(truth.position.x()));
    cell(num(truth.position.y()));
    out += '\n';
  }
  return out;
}

}  // namespace vigil::io
