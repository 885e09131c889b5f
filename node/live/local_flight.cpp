#include "node/live/local_flight.hpp"

#include <cassert>

#include "dynamics/envelope.hpp"
#include "node/io/csv_writer.hpp"

namespace disnode::node {

std::string state_csv_header() {
  std::string header = "t,id";
  for (const StateColumn& column : kStateColumns) (header += ',') += column.name;
  return header;
}

void write_state_fields(CsvWriter& csv, const dyn::Snapshot& s) {
  csv.field(s.id);
  for (const StateColumn& column : kStateColumns) csv.field(column.value(s));
}

LocalFlight::LocalFlight(const config::Exercise& exercise, dyn::OrientationMethod method,
                         const std::optional<std::filesystem::path>& controls_override,
                         dyn::FleetOptions fleet_options)
    : fleet_(fleet_options), setups_(exercise.aircraft) {
  for (const config::AircraftSetup& setup : setups_) {
    const config::Specification* spec = exercise.find_specification(setup.initial.type);
    // load_exercise resolves every type, so a miss here is a bug, not bad input
    assert(spec != nullptr);
    specs_.push_back(spec);
    std::size_t i = 0;
    try {
      i = fleet_.add(spec->spec, setup.initial, method);
    } catch (const dyn::TrimError& error) {
      // the specification cannot fly this flight: point at it
      throw config::ParseError(spec->location, error.what());
    }
    trim_controls_.push_back(fleet_.controls(i));

    // piloted aircraft fly their schedule; the command line's replaces the exercise's
    std::optional<config::ControlSchedule> schedule;
    if (setup.initial.status == dyn::FlightStatus::piloted) {
      if (controls_override) {
        schedule = config::load_controls(*controls_override);
      } else if (!setup.controls_path.empty()) {
        schedule = config::load_controls(setup.controls_path);
      }
    }
    schedules_.push_back(std::move(schedule));
  }
  live_controls_.assign(setups_.size(), std::nullopt);
  envelope_warned_.assign(setups_.size(), false);
  contact_reported_.assign(setups_.size(), false);
}

std::string LocalFlight::check_envelope(std::size_t i, const dyn::Snapshot& s) {
  if (envelope_warned_[i]) return {};
  std::string outside = dyn::outside_envelope(s);
  envelope_warned_[i] = !outside.empty();
  return outside;
}

void LocalFlight::restart(std::size_t i) {
  fleet_.restart(i, specs_[i]->spec, setups_[i].initial);
  trim_controls_[i] = fleet_.controls(i);
  envelope_warned_[i] = false;
  contact_reported_[i] = false;
}

const std::vector<std::size_t>& LocalFlight::new_ground_contacts() {
  new_contacts_.clear();
  for (std::size_t i = 0; i < fleet_.size(); ++i) {
    if (contact_reported_[i] || fleet_.ground_contact(i).touchdown == dyn::Touchdown::none) {
      continue;
    }
    contact_reported_[i] = true;
    new_contacts_.push_back(i);
  }
  return new_contacts_;
}

void LocalFlight::apply_controls(double t_s) {
  // piloted aircraft only: they alone have schedules and take test inputs
  const dyn::Controls offset = test_input_offset(test_inputs_, t_s);
  for (std::size_t i = 0; i < schedules_.size(); ++i) {
    const bool piloted = setups_[i].initial.status == dyn::FlightStatus::piloted;
    if (piloted && live_controls_[i]) {
      fleet_.set_controls(i, *live_controls_[i]);
      continue;
    }
    if (!piloted || (!schedules_[i] && test_inputs_.empty())) continue;
    dyn::Controls c = schedules_[i] ? schedules_[i]->at(t_s, trim_controls_[i]) : trim_controls_[i];
    if (!test_inputs_.empty()) {  // (a schedule's -0 stays -0 without them)
      c.elevator += offset.elevator;
      c.aileron += offset.aileron;
      c.rudder += offset.rudder;
      c.throttle += offset.throttle;
    }
    fleet_.set_controls(i, c);
  }
}

void LocalFlight::next_frame(double dt_s, double t_s) {
  fleet_.advance(dt_s);
  apply_controls(t_s);
}

void LocalFlight::set_live_controls(std::size_t i, std::optional<dyn::Controls> controls) {
  // back from live controls without a schedule: the trim, not the stick's last position
  if (live_controls_[i] && !controls) fleet_.set_controls(i, trim_controls_[i]);
  live_controls_[i] = controls;
}

pdu::EntityId aircraft_entity_id(const config::NetworkSettings& network, int id) {
  const int past = (id - 1) / pdu::kMaxIdNumber;  // 0 for every id of an exercise file
  return {network.site, static_cast<std::uint16_t>(network.application + past),
          static_cast<std::uint16_t>(id - past * pdu::kMaxIdNumber)};
}

int aircraft_id(const config::NetworkSettings& network, const pdu::EntityId& entity) {
  return (entity.application - network.application) * pdu::kMaxIdNumber + entity.entity;
}

dis::Announcer make_announcer(const LocalFlight& flight, const config::NetworkSettings& network,
                              pdu::TimeReference time_reference,
                              std::optional<dyn::DrAlgorithm> algorithm) {
  std::vector<dis::LocalEntity> entities;
  for (std::size_t i = 0; i < flight.fleet().size(); ++i) {
    const config::AircraftSetup& setup = flight.setup(i);
    entities.push_back({.entity_id = aircraft_entity_id(network, setup.initial.id),
                        .entity_type = setup.entity_type,
                        .force_id = setup.force_id,
                        .marking = setup.marking,
                        .algorithm = algorithm.value_or(setup.dr_algorithm)});
  }
  return dis::Announcer(entities, {.protocol_version = network.protocol_version(),
                                   .exercise_id = network.exercise_id,
                                   .send_policy = network.send_policy,
                                   .time_reference = time_reference});
}

}  // namespace disnode::node
