#include "node/sweep/sweep_engine.hpp"

#include <algorithm>
#include <cmath>

#include "dis/dis_mapping.hpp"
#include "dynamics/units.hpp"

namespace disnode::node {

namespace {

config::NetworkSettings with_policy(config::NetworkSettings network, const dyn::SendPolicy& p) {
  const dyn::DrAlgorithm default_algorithm = network.send_policy.algorithm;
  network.send_policy = p;
  network.send_policy.algorithm = default_algorithm;
  return network;
}

}  // namespace

TruthFlight::TruthFlight(const config::Exercise& exercise, double rate_hz)
    : flight_(exercise, dyn::OrientationMethod::quaternion),
      plane_(dyn::geodetic_from_deg(exercise.origin.latitude_deg, exercise.origin.longitude_deg,
                                    exercise.origin.altitude_m)),
      frame_step_s_(1.0 / rate_hz) {}

void TruthFlight::fly(std::size_t frames, TruthBlock& block) {
  dyn::Fleet& fleet = flight_.fleet();
  block.first_frame = next_frame_;
  block.frames = frames;
  block.aircraft = fleet.size();
  block.time_s.resize(frames);
  block.pose.resize(frames * fleet.size());
  block.motion.resize(frames * fleet.size());
  block.position_ned_m.resize(frames * fleet.size());
  for (std::size_t k = 0; k < frames; ++k, ++next_frame_) {
    // as `disnode fly`: frame 0 is the initial state; controls, then the state, then a step
    const double t_s = static_cast<double>(next_frame_) * frame_step_s_;
    if (next_frame_ > 0) {
      flight_.next_frame(frame_step_s_, t_s);
    } else {
      flight_.apply_controls(t_s);
    }
    block.time_s[k] = t_s;
    for (std::size_t i = 0; i < fleet.size(); ++i) {
      const dyn::EntityTruth truth = dis::ecef_truth(fleet.snapshot(i), plane_, t_s);
      const std::size_t j = k * fleet.size() + i;
      block.pose[j] = {truth.location_ecef_m, truth.orientation};
      block.motion[j] = {truth.velocity_ecef_mps, truth.acceleration_ecef_mps2,
                         truth.body_rates_rps};
      block.position_ned_m[j] = fleet.state(i).position_ned_m;
    }
  }
}

dyn::EntityTruth TruthBlock::at(std::size_t frame, std::size_t i) const {
  const std::size_t j = frame * aircraft + i;
  return {.time_s = time_s[frame],
          .location_ecef_m = pose[j].location_ecef_m,
          .velocity_ecef_mps = motion[j].velocity_ecef_mps,
          .acceleration_ecef_mps2 = motion[j].acceleration_ecef_mps2,
          .orientation = pose[j].orientation,
          .body_rates_rps = motion[j].body_rates_rps};
}

ConfigurationRun::ConfigurationRun(const TruthFlight& truth, const config::NetworkSettings& network,
                                   const Configuration& configuration, std::uint64_t seed,
                                   bool heartbeat_stagger, std::size_t listeners)
    : configuration_(configuration),
      network_(network),
      frame_step_s_(truth.frame_step_s()),
      window_frames_(static_cast<long>(std::ceil(1.0 / truth.frame_step_s() - 1e-9))),
      announcer_(make_announcer(truth.flight(), with_policy(network, configuration.policy),
                                pdu::TimeReference::absolute, configuration.algorithm)),
      receiver_(dis::EntityTableSettings{.entity_limit = truth.flight().fleet().size(),
                                         .frame_step_s = truth.frame_step_s()}),
      listeners_(listeners, area_of_interest(configuration, network)) {
  const LocalFlight& flight = truth.flight();
  for (std::size_t i = 0; i < flight.fleet().size(); ++i) {
    const auto entity = static_cast<std::uint32_t>(flight.setup(i).initial.id);
    links_.emplace_back(configuration.network, link_seed(seed, configuration.index, entity));
    if (aircraft_of_entity_.size() <= entity) aircraft_of_entity_.resize(entity + 1);
    aircraft_of_entity_[entity] = static_cast<std::uint32_t>(i);
    AircraftLoad& load = loads_.emplace_back();
    load.algorithm = configuration.algorithm.value_or(flight.setup(i).dr_algorithm);
    if (heartbeat_stagger) {
      const double n = static_cast<double>(flight.fleet().size());
      announcer_.stagger_first_heartbeat(
          i, configuration.policy.heartbeat_s * static_cast<double>(i) / n);
    }
  }
  if (listeners_.cells()) sent_cell_.assign(links_.size(), std::nullopt);
  link_busy_.assign(links_.size(), 0);
  sending_.reserve(links_.size());
  terms_.reserve(links_.size());
  term_aircraft_.reserve(links_.size());
  errors_.reserve(links_.size());
}

void ConfigurationRun::run(const TruthBlock& block) {
  for (std::size_t k = 0; k < block.frames; ++k) frame(block, k);
}

void ConfigurationRun::frame(const TruthBlock& block, std::size_t k) {
  const long frame_index = block.first_frame + static_cast<long>(k);
  const double t_s = static_cast<double>(frame_index) * frame_step_s_;

  // the owners send as the node's send policy says; the rest of the truth, which only a send
  // reads, is fetched while the others are judged
  const std::size_t first = k * block.aircraft;
  const std::span<const TruthPose> poses(&block.pose[first], block.aircraft);
  const std::span<const Eigen::Vector3d> positions(&block.position_ned_m[first], block.aircraft);
  listeners_.frame(t_s, positions);
  const std::optional<CellGroups>& cells = listeners_.cells();
  sending_.clear();
  for (std::size_t i = 0; i < block.aircraft; ++i) {
    const TruthPose& pose = poses[i];
    const TruthMotion& motion = block.motion[first + i];
    const bool due = announcer_.scheduler(i).due(t_s, pose.location_ecef_m, pose.orientation,
                                                 motion.body_rates_rps) != dyn::SendReason::none;
    // area of interest: a send whenever the aircraft's group is another than its last send's
    Cell cell{};
    bool crossed = false;
    if (cells) {
      cell = cells->cell_of(positions[i]);
      crossed = !sent_cell_[i] || cells->group_of(*sent_cell_[i]) != cells->group_of(cell);
    }
    if (due || crossed) {
      __builtin_prefetch(&motion);  // both cache lines it may span
      __builtin_prefetch(reinterpret_cast<const char*>(&motion) + sizeof motion - 1);
      sending_.push_back({static_cast<std::uint32_t>(i), crossed, cell});
    }
  }
  for (const auto& [i, crossed, cell] : sending_) {
    dyn::SendReason reason{};
    const std::span<const std::byte> pdu = announcer_.update(i, block.at(k, i), reason, crossed);
    AircraftLoad& load = loads_[i];
    const auto bytes = static_cast<std::uint16_t>(pdu.size() + kFrameOverheadBytes);
    if (cells) {
      // to its cell's group, and after a crossing to the group it left too
      const std::optional<Cell> left =
          crossed && sent_cell_[i] ? sent_cell_[i] : std::optional<Cell>{};
      listeners_.sent(i, bytes, cell, left);
      sent_cell_[i] = cell;
    } else {
      listeners_.sent(i, bytes, {});
    }
    ++load.pdus;
    load.frame_bytes += bytes;
    timeline_.push_back({t_s, i, reason, bytes});
    links_[i].send(pdu, t_s);
    link_busy_[i] = 1;
  }
  ++frames_;

  // what has arrived is decoded and taken, as the node takes it (idle links are not looked at)
  for (std::size_t i = 0; i < links_.size(); ++i) {
    if (!link_busy_[i]) continue;
    links_[i].deliver_until(t_s, [&](std::span<const std::byte> datagram) {
      if (pdu::decode_entity_state(datagram, incoming_).status != pdu::DecodeStatus::ok) return;
      receiver_.apply(incoming_, t_s, [](const dis::RemoteEntity&) {});
    });
    link_busy_[i] = links_[i].idle() ? 0 : 1;
  }

  // the error of everything the receiver draws, against the truth of this frame; then its
  // picture moves on to the next frame (the clock is simulated time)
  const double next_t_s = static_cast<double>(frame_index + 1) * frame_step_s_;
  terms_.clear();
  term_aircraft_.clear();
  receiver_.visit_and_advance(
      [&](const dis::RemoteEntity& e, const dyn::DrTrack& track) {
        const std::uint32_t i = aircraft_of_entity_[aircraft_id(network_, e.id)];
        const TruthPose& truth = poses[i];
        const Eigen::Quaterniond d = track.orientation().conjugate() * truth.orientation;
        terms_.push_back({(track.location_ecef_m() - truth.location_ecef_m).squaredNorm(),
                          d.vec().squaredNorm(), std::abs(d.w())});
        term_aircraft_.push_back(i);
      },
      next_t_s, [](const dis::RemoteEntity&) {});
  add_errors();
}

std::vector<BusiestSecond> ConfigurationRun::busiest_seconds() const {
  // the sends of each aircraft, in order: their indices in the timeline, aircraft by aircraft
  const std::size_t aircraft = loads_.size();
  std::vector<std::size_t> start(aircraft + 1, 0);
  for (std::size_t i = 0; i < aircraft; ++i) start[i + 1] = start[i] + loads_[i].pdus;
  std::vector<std::uint32_t> sends(timeline_.size());
  std::vector<std::size_t> next(start.begin(), start.end() - 1);
  for (std::size_t k = 0; k < timeline_.size(); ++k) {
    sends[next[timeline_[k].aircraft]++] = static_cast<std::uint32_t>(k);
  }

  // a window of the frames less than one second apart slides over each list
  const auto frame_of = [&](std::size_t k) {
    return std::lround(timeline_[k].t_s / frame_step_s_);
  };
  const auto busiest = [&](auto&& event, std::size_t count) {
    BusiestSecond peak, window;
    for (std::size_t first = 0, last = 0; last < count; ++last) {
      while (frame_of(event(first)) <= frame_of(event(last)) - window_frames_) {
        --window.pdus;
        window.bytes -= timeline_[event(first++)].frame_bytes;
      }
      ++window.pdus;
      window.bytes += timeline_[event(last)].frame_bytes;
      peak.pdus = std::max(peak.pdus, window.pdus);
      peak.bytes = std::max(peak.bytes, window.bytes);
    }
    return peak;
  };
  std::vector<BusiestSecond> peaks;
  for (std::size_t i = 0; i < aircraft; ++i) {
    peaks.push_back(busiest([&](std::size_t k) { return sends[start[i] + k]; }, loads_[i].pdus));
  }
  peaks.push_back(busiest([](std::size_t k) { return k; }, timeline_.size()));
  return peaks;
}

void ConfigurationRun::add_errors() {
  errors_.resize(terms_.size());
  dyn::dr_errors(terms_, errors_);
  for (std::size_t k = 0; k < terms_.size(); ++k) {
    loads_[term_aircraft_[k]].error.add(errors_[k].position_m, errors_[k].orientation_rad);
  }
}

}  // namespace disnode::node
