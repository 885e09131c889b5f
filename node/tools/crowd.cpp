#include "node/tools/crowd.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>
#include <string>

#include "node/io/usage_error.hpp"

namespace disnode::node {

void append_crowd(config::Exercise& exercise, const config::Crowd& crowd) {
  if (exercise.specifications.empty()) {
    throw UsageError("crowd: " + exercise.path.string() +
                     " loads no aircraft specification to fly the crowd with");
  }
  const config::Specification& spec = exercise.specifications.front();
  std::mt19937_64 random(crowd.seed);
  const auto uniform = [&](double low, double high) {
    return std::uniform_real_distribution<double>(low, high)(random);
  };
  constexpr double kDeg = std::numbers::pi / 180;
  const double half_m = 500 * crowd.area_km;

  int last_id = 0;
  for (const config::AircraftSetup& a : exercise.aircraft)
    last_id = std::max(last_id, a.initial.id);
  exercise.aircraft.reserve(exercise.aircraft.size() + crowd.count);
  for (std::size_t k = 1; k <= crowd.count; ++k) {
    config::AircraftSetup a;
    dyn::InitialState& s = a.initial;
    s.id = last_id + static_cast<int>(k);
    s.type = spec.spec.type;
    s.status = k % 2 == 1 ? dyn::FlightStatus::level_turn : dyn::FlightStatus::g_turn;
    s.position_ned_m = {uniform(-half_m, half_m), uniform(-half_m, half_m), -uniform(1000, 6000)};
    s.velocity_body_mps = {uniform(120, 250), 0, 0};
    s.heading_rad = uniform(-std::numbers::pi, std::numbers::pi);
    s.bank_rad = uniform(5, 30) * kDeg * (uniform(0, 1) < 0.5 ? -1 : 1);
    s.roll_rad = s.bank_rad;
    // a steady climbing turn at climb angle gamma has n = cos(gamma) / cos(phi)
    if (s.status == dyn::FlightStatus::g_turn) {
      s.load_factor = std::cos(uniform(1, 4) * kDeg) / std::cos(s.bank_rad);
    }
    a.entity_type = spec.entity_type;
    a.force_id = static_cast<std::uint8_t>(1 + k % 2);
    a.marking = "CROWD " + std::to_string(k);
    a.dr_algorithm = exercise.network.send_policy.algorithm;
    exercise.aircraft.push_back(std::move(a));
  }
}

void make_crowd(config::Exercise& exercise, const config::Crowd& crowd) {
  exercise.aircraft.clear();
  append_crowd(exercise, crowd);
}

}  // namespace disnode::node
