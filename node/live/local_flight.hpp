#pragma once
// The aircraft an exercise gives this process to fly, ready to step: the fleet, each aircraft's
// setup and its controls schedule. Shared by `disnode fly` and `disnode run`.

#include <array>
#include <filesystem>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "config/controls.hpp"
#include "config/exercise.hpp"
#include "dis/announcer.hpp"
#include "dynamics/fleet.hpp"
#include "node/live/test_input.hpp"
#include "pdu/timestamp.hpp"

namespace disnode::node {

// One number column of aircraft truth: its name in the CSV and its value in a snapshot.
struct StateColumn {
  std::string_view name;
  double (*value)(const dyn::Snapshot& s);
};

// The columns of aircraft truth (`disnode fly`'s CSV, `run`'s local.csv, the arrays of the
// Python module's fly()) after t (s) and id, in order.
inline constexpr std::array<StateColumn, 25> kStateColumns{{
    {"x_n", [](const dyn::Snapshot& s) { return s.position_ned_m[0]; }},
    {"y_e", [](const dyn::Snapshot& s) { return s.position_ned_m[1]; }},
    {"z_d", [](const dyn::Snapshot& s) { return s.position_ned_m[2]; }},
    {"u", [](const dyn::Snapshot& s) { return s.velocity_body_mps[0]; }},
    {"v", [](const dyn::Snapshot& s) { return s.velocity_body_mps[1]; }},
    {"w", [](const dyn::Snapshot& s) { return s.velocity_body_mps[2]; }},
    {"p", [](const dyn::Snapshot& s) { return s.body_rates_rps[0]; }},
    {"q", [](const dyn::Snapshot& s) { return s.body_rates_rps[1]; }},
    {"r", [](const dyn::Snapshot& s) { return s.body_rates_rps[2]; }},
    {"q0", [](const dyn::Snapshot& s) { return s.attitude[0]; }},
    {"q1", [](const dyn::Snapshot& s) { return s.attitude[1]; }},
    {"q2", [](const dyn::Snapshot& s) { return s.attitude[2]; }},
    {"q3", [](const dyn::Snapshot& s) { return s.attitude[3]; }},
    {"psi", [](const dyn::Snapshot& s) { return s.euler.psi_rad; }},
    {"theta", [](const dyn::Snapshot& s) { return s.euler.theta_rad; }},
    {"phi", [](const dyn::Snapshot& s) { return s.euler.phi_rad; }},
    {"alpha", [](const dyn::Snapshot& s) { return s.alpha_rad; }},
    {"beta", [](const dyn::Snapshot& s) { return s.beta_rad; }},
    {"vt", [](const dyn::Snapshot& s) { return s.airspeed_mps; }},
    {"rpm", [](const dyn::Snapshot& s) { return s.rpm; }},
    {"thrust", [](const dyn::Snapshot& s) { return s.thrust_n; }},
    {"elevator", [](const dyn::Snapshot& s) { return s.elevator_rad; }},
    {"aileron", [](const dyn::Snapshot& s) { return s.aileron_rad; }},
    {"rudder", [](const dyn::Snapshot& s) { return s.rudder_rad; }},
    {"throttle", [](const dyn::Snapshot& s) { return s.throttle; }},
}};

// The CSV header of aircraft truth: "t,id," and the names of kStateColumns.
std::string state_csv_header();

class CsvWriter;

// Writes id and every column of kStateColumns (after t, which the caller has written).
void write_state_fields(CsvWriter& csv, const dyn::Snapshot& s);

class LocalFlight {
 public:
  // Adds every aircraft of the exercise to a fleet (trimming piloted ones) and loads their
  // controls files; `controls_override`, when given, replaces the schedule of every piloted
  // aircraft. Throws config::ParseError (a trim that fails is one, at the specification's type
  // line) or dyn::ScriptError.
  LocalFlight(const config::Exercise& exercise, dyn::OrientationMethod method,
              const std::optional<std::filesystem::path>& controls_override = std::nullopt,
              dyn::FleetOptions fleet_options = {});

  // Adds these test inputs to every piloted aircraft's controls from now on.
  void set_test_inputs(std::vector<TestInput> inputs) { test_inputs_ = std::move(inputs); }

  // Sets each piloted aircraft's controls to its schedule's at time t_s (from the start), plus
  // the test inputs; an aircraft with live controls takes those instead.
  void apply_controls(double t_s);

  // The step from one frame to the next, as every frame loop takes it (`fly`, `run`, the sweep,
  // `snapshot`): every aircraft advanced by dt_s, then the controls for the step after it set
  // for the new frame's time t_s, as apply_controls(t_s). The first frame is the initial state:
  // apply_controls() alone.
  void next_frame(double dt_s, double t_s);

  // Live controls (a stick at the web seat) for piloted aircraft i, in place of its schedule
  // until cleared with nullopt: then it flies its schedule again, or holds its trim.
  void set_live_controls(std::size_t i, std::optional<dyn::Controls> controls);
  // The controls aircraft i was trimmed with.
  const dyn::Controls& trim_controls(std::size_t i) const { return trim_controls_[i]; }

  // Calls shoot(i, weapon, target) for each shot that aircraft i's controls file (its `fire`
  // column) or the exercise file (its `fire` list, which may name a target's call sign) asks
  // for after after_s, up to and including upto_s (fleet time, s); none of a held aircraft.
  template <typename Shoot>
  void shots_between(double after_s, double upto_s, Shoot&& shoot) const {
    for (std::size_t i = 0; i < setups_.size(); ++i) {
      if (fleet_.held(i)) continue;
      if (schedules_[i]) {
        schedules_[i]->fires_between(after_s, upto_s,
                                     [&](config::Weapon weapon) { shoot(i, weapon, ""); });
      }
      for (const config::FireOrder& order : setups_[i].fire) {
        if (order.t_s > after_s && order.t_s <= upto_s) shoot(i, order.weapon, order.target);
      }
    }
  }

  // Puts aircraft i back at its initial state, flying (dyn::Fleet::restart): its trim found
  // again, and its envelope and ground contact reported anew.
  void restart(std::size_t i);

  // The first time aircraft i's snapshot leaves the model's envelope, what is outside it
  // (dyn::outside_envelope); an empty text otherwise and at every later call: one warning per
  // aircraft.
  std::string check_envelope(std::size_t i, const dyn::Snapshot& s);

  // The aircraft (fleet indices) that have reached the ground since the last call, each once:
  // call after every fleet().advance(); fleet().ground_contact(i) says where, when and how
  // (landed or crashed).
  const std::vector<std::size_t>& new_ground_contacts();

  dyn::Fleet& fleet() { return fleet_; }
  const dyn::Fleet& fleet() const { return fleet_; }
  // The setup of aircraft i, in the fleet's order.
  const config::AircraftSetup& setup(std::size_t i) const { return setups_[i]; }
  std::span<const config::AircraftSetup> setups() const { return setups_; }
  const config::Specification& specification(std::size_t i) const { return *specs_[i]; }

 private:
  dyn::Fleet fleet_;
  std::vector<config::AircraftSetup> setups_;
  std::vector<const config::Specification*> specs_;  // into the exercise, which outlives this
  std::vector<std::optional<config::ControlSchedule>> schedules_;
  std::vector<dyn::Controls> trim_controls_;
  std::vector<std::optional<dyn::Controls>> live_controls_;
  std::vector<TestInput> test_inputs_;
  std::vector<bool> envelope_warned_;
  std::vector<bool> contact_reported_;
  std::vector<std::size_t> new_contacts_;
};

// The DIS entity id of the aircraft with this id, of a node with this [network]: its site and
// application, the id as the entity number. An id past the entity numbers (a sweep's crowd, over
// 65533) goes on in the applications after [network]'s: 65534 is application + 1, entity 1.
pdu::EntityId aircraft_entity_id(const config::NetworkSettings& network, int id);
// The id of the aircraft of that DIS entity id (its inverse).
int aircraft_id(const config::NetworkSettings& network, const pdu::EntityId& entity);

// The announcer of a flight's aircraft, with the [network] table's identity (aircraft_entity_id),
// version and send policy: each aircraft's own DR algorithm unless `algorithm` names one for all.
dis::Announcer make_announcer(const LocalFlight& flight, const config::NetworkSettings& network,
                              pdu::TimeReference time_reference,
                              std::optional<dyn::DrAlgorithm> algorithm = std::nullopt);

}  // namespace disnode::node
