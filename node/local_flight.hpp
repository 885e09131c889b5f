#pragma once
// The aircraft an exercise gives this process to fly, ready to step: the fleet, each aircraft's
// setup and its controls schedule. Shared by `disnode fly` and `disnode run`.

#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "config/controls.hpp"
#include "config/exercise.hpp"
#include "dis/announcer.hpp"
#include "dynamics/fleet.hpp"
#include "node/test_input.hpp"
#include "pdu/timestamp.hpp"

namespace disnode::node {

// The CSV header of aircraft truth: `disnode fly` output and `run`'s local.csv.
inline constexpr std::string_view kStateCsvHeader =
    "t,id,x_n,y_e,z_d,u,v,w,p,q,r,q0,q1,q2,q3,psi,theta,phi,alpha,beta,vt,rpm,thrust,"
    "elevator,aileron,rudder,throttle";

class CsvWriter;

// Writes every column of kStateCsvHeader after t (which the caller has written).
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

  // Live controls (a stick at the web seat) for piloted aircraft i, in place of its schedule
  // until cleared with nullopt: then it flies its schedule again, or holds its trim.
  void set_live_controls(std::size_t i, std::optional<dyn::Controls> controls);
  // The controls aircraft i was trimmed with.
  const dyn::Controls& trim_controls(std::size_t i) const { return trim_controls_[i]; }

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

// The announcer of a flight's aircraft, with the [network] table's identity, version and send
// policy: each aircraft's own DR algorithm unless `algorithm` names one for all.
dis::Announcer make_announcer(const LocalFlight& flight, const config::NetworkSettings& network,
                              pdu::TimeReference time_reference,
                              std::optional<dyn::DrAlgorithm> algorithm = std::nullopt);

}  // namespace disnode::node
