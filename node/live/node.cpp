#include "node/live/node.hpp"

#include <spdlog/spdlog.h>

#include <boost/asio/ip/address_v4.hpp>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <optional>
#include <type_traits>
#include <utility>
#include <variant>

#include "config/text.hpp"
#include "dis/dis_mapping.hpp"
#include "dis/management.hpp"
#include "dynamics/error.hpp"
#include "dynamics/units.hpp"
#include "node/io/json_text.hpp"
#include "node/io/usage_error.hpp"
#include "node/live/snapshot.hpp"
#include "pdu/timestamp.hpp"

namespace disnode::node {

namespace {

// What a destroyed aircraft's surfaces are left at: the stick a little to the right, so that
// it rolls off into a spiral as it falls.
constexpr dyn::Controls kWreckControls{.elevator = 0, .aileron = 0.3, .rudder = 0, .throttle = 0};

config::NetworkSettings with_overrides(config::NetworkSettings n, const NodeOptions& o) {
  // the parser and the command line check their ranges
  if (o.site) n.site = *o.site;
  if (o.application) n.application = *o.application;
  n.transport.more_groups = n.area_of_interest.has_value();
  return n;
}

// the statistics of both sample sets together
dis::DrErrorStats combined(dis::DrErrorStats a, const dis::DrErrorStats& b) {
  a.samples += b.samples;
  a.sum_sq_position_m2 += b.sum_sq_position_m2;
  a.max_position_m = std::max(a.max_position_m, b.max_position_m);
  a.sum_sq_orientation_rad2 += b.sum_sq_orientation_rad2;
  a.max_orientation_rad = std::max(a.max_orientation_rad, b.max_orientation_rad);
  return a;
}

// The Acknowledge flag of the requests a node answers (simulation management's), none for the
// other PDUs.
template <class Pdu>
constexpr std::optional<pdu::AcknowledgeFlag> acknowledge_flag() {
  if constexpr (std::is_same_v<Pdu, pdu::StopFreeze>) {
    return pdu::AcknowledgeFlag::stop_freeze;
  } else if constexpr (std::is_same_v<Pdu, pdu::StartResume>) {
    return pdu::AcknowledgeFlag::start_resume;
  } else if constexpr (std::is_same_v<Pdu, pdu::CreateEntity>) {
    return pdu::AcknowledgeFlag::create_entity;
  } else if constexpr (std::is_same_v<Pdu, pdu::RemoveEntity>) {
    return pdu::AcknowledgeFlag::remove_entity;
  } else {
    return std::nullopt;
  }
}

}  // namespace

Node::Node(boost::asio::io_context& io, const config::Exercise& exercise,
           const NodeOptions& options)
    : network_(with_overrides(exercise.network, options)),
      frame_step_s_(1.0 / options.rate_hz),
      plane_(dyn::geodetic_from_deg(exercise.origin.latitude_deg, exercise.origin.longitude_deg,
                                    exercise.origin.altitude_m)),
      flight_(exercise, dyn::OrientationMethod::quaternion),
      announcer_(make_announcer(flight_, network_, pdu::TimeReference::absolute)),
      transport_(io, network_.transport),
      table_(dis::EntityTableSettings{.entity_limit = network_.entity_limit,
                                      .frame_step_s = frame_step_s_,
                                      .timeout_s = 2.4 * network_.send_policy.heartbeat_s}),
      battle_(exercise, flight_.setups(), plane_,
              {.site = network_.site,
               .application = network_.application,
               .protocol_version = network_.protocol_version(),
               .exercise_id = network_.exercise_id,
               .send_policy = network_.send_policy}) {
  if (network_.send_policy.heartbeat_s <= 0) {
    throw UsageError(
        "network.heartbeat_s: a node needs a heartbeat (peers time entities out "
        "after 2.4 heartbeats)");
  }
  if (options.log_dir) {
    logs_ = std::make_unique<RunLogs>(*options.log_dir, plane_, options.log_limit_bytes);
  }
  if (options.render) {
    check_view(options.render->view, flight_);
    render_ = std::make_unique<RenderWorker>(*options.render);
    world_view_.emplace(options.render->view, options.render->trail_s);
    render_period_s_ = 1.0 / options.render->fps;
  }
  std::size_t reserve = 0;
  for (std::size_t i = 0; i < flight_.fleet().size(); ++i) {
    if (flight_.setup(i).reserve) {
      flight_.fleet().hold(i);
      ++reserve;
    }
  }
  if (network_.area_of_interest) {
    listen_to_cells_ = options.listen_to_cells;
    interest_.emplace(*network_.area_of_interest);
    sent_group_.assign(flight_.fleet().size(), std::nullopt);
  }
  if (options.wait_start) {
    freeze_.frozen = true;  // from the first frame, which sets since_unix_s
    freeze_.behavior = pdu::FrozenBehavior::transmit_updates | pdu::FrozenBehavior::process_updates;
    set_views_frozen(true);
  }
  spdlog::info("node {}:{} exercise {}: {} local aircraft ({} in reserve), {} {}:{} on {}",
               network_.site, network_.application, network_.exercise_id, announcer_.size(),
               reserve,
               network_.transport.mode == TransportMode::multicast ? "multicast" : "datagrams",
               network_.transport.group, network_.transport.port, network_.transport.interface);
}

void Node::frame(double unix_s, std::uint64_t frames) {
  // local aircraft: through the frames skipped, if any, then on to this one, each step taking
  // the controls of the time it starts at; the shots of the time flown (on the first frame,
  // those of its time and before)
  const double before_s = started_ ? flight_.fleet().time_s() : -1;
  if (!started_) {
    start_unix_s_ = unix_s;
    started_ = true;
    flight_.apply_controls(flight_.fleet().time_s());
    if (freeze_.frozen) {
      freeze_.since_unix_s = unix_s;
      spdlog::info("waiting for a Start/Resume (--wait-start): frozen");
    }
  } else if (!freeze_.frozen) {
    for (std::uint64_t k = 0; k < frames; ++k) {
      flight_.next_frame(frame_step_s_, flight_.fleet().time_s() + frame_step_s_);
    }
  }
  const double sim_t_s = flight_.fleet().time_s();
  if (!freeze_.frozen) {
    flight_.shots_between(before_s, sim_t_s,
                          [&](std::size_t i, config::Weapon weapon, std::string_view target) {
                            battle_.fire(i, weapon, std::string(target));
                          });
  }
  note_ground_contacts(unix_s);

  // remote entities: dead reckoning to this frame; the silent ones go (frozen, they stay put)
  for (std::uint64_t k = 0; k < frames && !freeze_.frozen; ++k) {
    table_.advance(unix_s, [&](const dis::RemoteEntity& e) { note_left(e, unix_s, "timed out"); });
  }
  table_unix_s_ = unix_s;

  // what the network brought since the last look, then the battle's frame: shots, missiles,
  // rounds arriving, collisions (frozen, nothing moves)
  place_own();
  if (interest_ && listen_to_cells_ && unix_s >= next_interest_unix_s_) {
    next_interest_unix_s_ = unix_s + kInterestPeriodS;
    update_interest(unix_s);
  }
  take_waiting();
  if (!freeze_.frozen) {
    battle_.frame(unix_s, frame_step_s_ * static_cast<double>(frames), own_, table_, outbox_,
                  reports_);
  }
  carry_out(unix_s);

  // local aircraft: tell the others what changed; frozen, they are still (no velocity, no
  // turn), and heard only if the freeze says to transmit
  const dyn::Fleet& fleet = flight_.fleet();
  const bool transmit =
      !freeze_.frozen || pdu::has(freeze_.behavior, pdu::FrozenBehavior::transmit_updates);
  for (std::size_t i = 0; i < fleet.size(); ++i) {
    if (fleet.held(i)) continue;  // not in the exercise
    const dyn::Snapshot& s = snapshots_[i];
    dyn::EntityTruth truth = dis::ecef_truth(s, plane_, unix_s);
    if (freeze_.frozen) {
      truth.velocity_ecef_mps.setZero();
      truth.acceleration_ecef_mps2.setZero();
      truth.body_rates_rps.setZero();
    }
    // area of interest: an aircraft that crossed into another cell's group is announced at once
    const bool crossed = interest_ && sent_group_[i] != group_of(i);
    dyn::SendReason reason{};
    const std::span<const std::byte> pdu =
        transmit ? announcer_.update(i, truth, reason, crossed) : std::span<const std::byte>{};
    if (!pdu.empty() && !send(i, pdu, unix_s)) announcer_.take_back(i);
    if (const std::string outside = flight_.check_envelope(i, s); !outside.empty()) {
      spdlog::warn("aircraft {} left the model's envelope: {} (further excursions not reported)",
                   s.id, outside);
    }
    if (logs_) logs_->local(unix_s, s);
  }

  // the picture, when one is due; the drawing thread skips it if still busy
  if (render_ && sim_t_s >= next_render_s_) {
    next_render_s_ += render_period_s_;
    render_->offer(world_view_->update(sim_t_s, flight_, &table_, plane_, &battle_, unix_s));
  }

  // remote entities as this node draws them, and the frame's rows off to the log writer
  if (logs_) {
    for (const dis::RemoteEntity& e : table_.entities()) {
      const dyn::DrTrack& track = table_.track_of(e);
      logs_->remote(unix_s, e.id, track.location_ecef_m(), track.orientation());
    }
    logs_->end_frame();
  }
  ++counters_.frames;
}

void Node::note_ground_contacts(double unix_s) {
  const dyn::Fleet& fleet = flight_.fleet();
  for (const std::size_t i : flight_.new_ground_contacts()) {
    const dyn::GroundContact& g = fleet.ground_contact(i);
    const bool crashed = g.touchdown == dyn::Touchdown::crashed;
    const pdu::EntityId& id = announcer_.pdu(i).entity_id;
    spdlog::warn("aircraft {} {} at x_n {:.1f} m, y_e {:.1f} m (descent {:.2f} m/s); {}", id.entity,
                 crashed ? "crashed into the ground" : "landed", g.position_ned_m.x(),
                 g.position_ned_m.y(), g.descent_rate_mps,
                 crashed ? "frozen where it hit, announced destroyed" : "stopped there");
    if (logs_) logs_->event(unix_s, crashed ? EventKind::crashed : EventKind::landed, id, 0);
    if (crashed) {
      send(i,
           announcer_.set_appearance(i, dis::kAppearanceDamageMask, dis::kAppearanceDestroyed,
                                     dis::ecef_truth(fleet.snapshot(i), plane_, unix_s)),
           unix_s);
    }
  }
}

void Node::take_waiting() {
  transport_.receive_all([&](const Datagram& d) { receive(d, table_unix_s_); },
                         kMaxDatagramsPerFrame);
  const std::uint64_t dropped = transport_.counters().datagrams_dropped;
  if (dropped != dropped_logged_) {
    if (logs_) logs_->event(table_unix_s_, EventKind::dropped, {}, dropped - dropped_logged_);
    dropped_logged_ = dropped;
    counters_.dropped = dropped;
  }
}

void Node::receive(const Datagram& datagram, double unix_s) {
  // this node's own datagrams are known by their source, whatever they carry
  if (transport_.is_own(datagram)) {
    ++counters_.own;
    return;
  }
  pdu::DecodeResult result = pdu::decode_entity_state(datagram.bytes, incoming_);
  const pdu::EntityId& id = incoming_.entity_id;

  // simulation management of this exercise: obeyed whatever the freeze; fire, detonation and
  // collision: the battle's, unless frozen without processing
  if (result.status == pdu::DecodeStatus::other_pdu_type &&
      incoming_.header.exercise_id == network_.exercise_id) {
    const auto family = static_cast<pdu::ProtocolFamily>(incoming_.header.protocol_family);
    const auto type = static_cast<pdu::PduType>(incoming_.header.pdu_type);
    const bool interaction =
        family == pdu::ProtocolFamily::warfare ||
        (family == pdu::ProtocolFamily::entity_information && type == pdu::PduType::collision);
    if (family == pdu::ProtocolFamily::simulation_management || interaction) {
      result = pdu::decode_pdu(datagram.bytes, decoded_);
      if (result.status == pdu::DecodeStatus::ok) {
        if (!interaction) {
          obey(datagram, unix_s);
        } else if (freeze_.frozen &&
                   !pdu::has(freeze_.behavior, pdu::FrozenBehavior::process_updates)) {
          ++counters_.updates_ignored_frozen;
        } else {
          ++counters_.interactions_received;
          heard(unix_s);
        }
        return;
      }
    }
  }

  // what is not an Entity State PDU of this exercise from another node is counted and left
  if (result.status == pdu::DecodeStatus::other_pdu_type) {
    ++(incoming_.header.exercise_id == network_.exercise_id ? counters_.other_pdu_types
                                                            : counters_.foreign);
    return;
  }
  if (result.status != pdu::DecodeStatus::ok) {
    ++counters_.malformed;
    if (logs_) logs_->event(unix_s, EventKind::malformed, {}, datagram.bytes.size());
    if (malformed_log_.allow(unix_s)) {
      spdlog::warn(
          "malformed datagram from {} ({} bytes): {} at byte {} ({} more since the "
          "last report)",
          datagram.source.address().to_string(), datagram.bytes.size(),
          pdu::to_string(result.status), result.offset, malformed_log_.held_back());
    }
    return;
  }
  if (incoming_.header.exercise_id != network_.exercise_id) {
    ++counters_.foreign;
    return;
  }
  // another sender with this node's site and application: two workstations started from one
  // exercise file, say; its entities are kept apart from this node's (not taken at all)
  if (id.site == network_.site && id.application == network_.application) {
    ++counters_.identity_conflicts;
    if (logs_) logs_->event(unix_s, EventKind::identity_conflict, id, datagram.bytes.size());
    if (conflict_log_.allow(unix_s)) {
      spdlog::warn(
          "identity conflict: {}:{} sends as site:application {}:{}, this node's own; its "
          "PDUs are not taken. Give one of the two nodes another identity (--site or "
          "--application of disnode run, or [network] site and application) ({} more since the "
          "last report)",
          datagram.source.address().to_string(), datagram.source.port(), id.site, id.application,
          conflict_log_.held_back());
    }
    return;
  }
  // DIS: 0 is "no entity", 0xFFFF "all of them" and 0xFFFE "request assignment", in each of
  // the three numbers
  if (!pdu::is_single_entity(id)) {
    ++counters_.bad_entity_ids;
    return;
  }

  if (freeze_.frozen && !pdu::has(freeze_.behavior, pdu::FrozenBehavior::process_updates)) {
    ++counters_.updates_ignored_frozen;
    return;
  }
  ++counters_.pdus_received;
  counters_.bytes_received += datagram.bytes.size();
  if (logs_) logs_->event(unix_s, EventKind::received, id, datagram.bytes.size());
  const dis::Arrival arrival = table_.apply(
      incoming_, unix_s, [&](const dis::RemoteEntity& e) { note_left(e, unix_s, "deactivated"); });
  switch (arrival) {
    case dis::Arrival::joined: {
      const dis::RemoteEntity& e = table_.entities().back();
      record(e, unix_s);
      if (joined_log_.allow(unix_s)) {
        spdlog::info("joined: {}:{}:{} \"{}\" type {} ({} more since the last report)", id.site,
                     id.application, id.entity, config::printable(e.marking.text()),
                     pdu::to_string(e.entity_type), joined_log_.held_back());
      }
      if (logs_) logs_->event(unix_s, EventKind::joined, id, datagram.bytes.size());
      break;
    }
    case dis::Arrival::updated:
      break;
    case dis::Arrival::duplicate:
      ++counters_.duplicates;
      break;
    case dis::Arrival::stale:
      ++counters_.stale;
      break;
    case dis::Arrival::future:
      ++counters_.future_timestamps;
      if (future_log_.allow(unix_s)) {
        spdlog::warn(
            "{}:{}:{} from {}: timestamp {:.3f} s past the hour ({}) is more than {} s ahead "
            "of this node's clock: refused (are the clocks synchronised?) ({} more since the "
            "last report)",
            id.site, id.application, id.entity, datagram.source.address().to_string(),
            pdu::timestamp_seconds(incoming_.header.timestamp),
            pdu::timestamp_reference(incoming_.header.timestamp) == pdu::TimeReference::absolute
                ? "absolute"
                : "relative",
            table_.settings().max_ahead_s, future_log_.held_back());
      }
      break;
    case dis::Arrival::refused:
      ++counters_.refused;
      if (logs_) logs_->event(unix_s, EventKind::refused, id, datagram.bytes.size());
      break;
    case dis::Arrival::left:
      break;
  }
}

void Node::obey(const Datagram& datagram, double unix_s) {
  std::visit(
      [&]<class Pdu>(const Pdu& request) {
        constexpr std::optional<pdu::AcknowledgeFlag> flag = acknowledge_flag<Pdu>();
        if constexpr (flag.has_value()) {
          if (!pdu::addresses_application(request.receiving_id, network_.site,
                                          network_.application)) {
            return;
          }
          ++counters_.management_requests;
          pdu::ResponseFlag response = pdu::ResponseFlag::unable_to_comply;
          const std::string from = datagram.source.address().to_string();
          if constexpr (std::is_same_v<Pdu, pdu::StopFreeze>) {
            response = stop_or_freeze(request, from, unix_s);
          } else if constexpr (std::is_same_v<Pdu, pdu::StartResume>) {
            response = start_or_resume(request, from, unix_s);
          } else {
            response = create_or_remove(request, from, unix_s);
          }
          acknowledge(request.header, request.originating_id, *flag, response, request.request_id,
                      unix_s);
        }
      },
      decoded_);
}

void Node::heard(double unix_s) {
  if (const auto* fire = std::get_if<pdu::Fire>(&decoded_)) {
    battle_.heard_fire(*fire, unix_s);
    if (fire_log_.allow(unix_s)) {
      spdlog::info("fire: {} at {} (event {}) ({} more since the last report)",
                   pdu::to_string(fire->firing_entity_id), pdu::to_string(fire->target_entity_id),
                   pdu::to_string(fire->event_id), fire_log_.held_back());
    }
  } else if (const auto* d = std::get_if<pdu::Detonation>(&decoded_)) {
    battle_.heard_detonation(*d, unix_s, own_, reports_);
  } else if (const auto* c = std::get_if<pdu::Collision>(&decoded_)) {
    battle_.heard_collision(*c, unix_s, own_, outbox_, reports_);
  }
}

void Node::place_own() {
  own_.resize(flight_.fleet().size());
  snapshots_.resize(flight_.fleet().size());
  for (std::size_t i = 0; i < own_.size(); ++i) place_own(i);
}

void Node::place_own(std::size_t i) {
  const dyn::Snapshot& s = snapshots_[i] = flight_.fleet().snapshot(i);
  const dyn::AircraftSpec& spec = flight_.specification(i).spec;
  const bool present = !flight_.fleet().held(i);
  own_[i] = {.id = announcer_.pdu(i).entity_id,
             .force_id = announcer_.pdu(i).force_id,
             .position_ned_m = s.position_ned_m,
             .velocity_ned_mps = s.velocity_ned_mps,
             .attitude = dyn::eigen_quaternion(s.attitude),
             .radius_m = 0.5 * spec.span_m,
             .mass_kg = spec.mass_kg,
             .flying = present && s.touchdown == dyn::Touchdown::none && !s.frozen,
             .present = present};
}

void Node::carry_out(double unix_s) {
  for (const battle::Outgoing& o : outbox_) send(o.about, o.bytes, unix_s);
  outbox_.clear();
  for (const battle::Report& r : reports_) report(r, unix_s);
  reports_.clear();
}

void Node::report(const battle::Report& r, double unix_s) {
  using Kind = battle::Report::Kind;
  const std::string event = pdu::to_string(r.event);
  const auto log = [&](EventKind kind) {
    if (logs_) logs_->event(unix_s, kind, r.id, 0, r.event, r.other);
  };
  switch (r.kind) {
    case Kind::fired:
      spdlog::info("aircraft {} fired its {} at {} (event {})", r.id.entity,
                   config::to_string(r.weapon), pdu::to_string(r.other), event);
      log(EventKind::fired);
      break;
    case Kind::detonation:
      spdlog::info("the {} of aircraft {} detonated: {}, {:.1f} m from {} (event {})",
                   config::to_string(r.weapon), r.id.entity, pdu::to_string(r.result), r.miss_m,
                   pdu::to_string(r.other), event);
      log(EventKind::detonation);
      break;
    case Kind::hit: {
      spdlog::warn("aircraft {} hit by {}: damage {} ({:.1f} m away; event {})", r.id.entity,
                   pdu::to_string(r.other), battle::to_string(r.damage), r.miss_m, event);
      log(EventKind::hit);
      const std::size_t i = r.aircraft;
      send(i,
           announcer_.set_appearance(i, battle::kDamageAppearanceMask,
                                     battle::appearance_bits(r.damage),
                                     dis::ecef_truth(flight_.fleet().snapshot(i), plane_, unix_s)),
           unix_s);
      break;
    }
    case Kind::destroyed:
      spdlog::warn("aircraft {} destroyed by {}: engine dead, it falls", r.id.entity,
                   pdu::to_string(r.other));
      log(EventKind::destroyed);
      flight_.fleet().disable(r.aircraft, kWreckControls);
      break;
    case Kind::collision:
      spdlog::warn("aircraft {} collided with {} at {:.1f} m/s (event {})", r.id.entity,
                   pdu::to_string(r.other), r.speed_mps, event);
      log(EventKind::collision);
      break;
    case Kind::no_lock:
      spdlog::warn("aircraft {}: no aircraft of another force in the missile's seeker: not fired",
                   r.id.entity);
      break;
    case Kind::empty:
      spdlog::warn("aircraft {} has no {} left to fire", r.id.entity, config::to_string(r.weapon));
      break;
  }
}

pdu::ResponseFlag Node::stop_or_freeze(const pdu::StopFreeze& stop, const std::string& from,
                                       double unix_s) {
  const std::string asker = dis::application_text(stop.originating_id);
  if (stop.reason == pdu::StopFreezeReason::termination) {
    if (!freeze_.stopped_by) {
      freeze_.stopped_by = "termination by " + asker;
      spdlog::info("stop (termination) from {} ({}): ending the run", asker, from);
      if (logs_) logs_->event(unix_s, EventKind::stopped, stop.originating_id, 0);
    }
    return pdu::ResponseFlag::able_to_comply;
  }
  if (!freeze_.frozen) {
    spdlog::info(
        "freeze ({}) from {} ({}): the aircraft stop{}{}", pdu::to_string(stop.reason), asker, from,
        pdu::has(stop.frozen_behavior, pdu::FrozenBehavior::transmit_updates) ? ", still heard"
                                                                              : "",
        pdu::has(stop.frozen_behavior, pdu::FrozenBehavior::process_updates) ? ", still listening"
                                                                             : "");
    if (logs_) logs_->event(unix_s, EventKind::frozen, stop.originating_id, 0);
  }
  freeze(stop.frozen_behavior, unix_s);
  return pdu::ResponseFlag::able_to_comply;
}

pdu::ResponseFlag Node::start_or_resume(const pdu::StartResume& start, const std::string& from,
                                        double unix_s) {
  if (freeze_.frozen) {
    spdlog::info("resume from {} ({}) after {:.1f} s frozen",
                 dis::application_text(start.originating_id), from, unix_s - freeze_.since_unix_s);
    if (logs_) logs_->event(unix_s, EventKind::resumed, start.originating_id, 0);
    resume(unix_s);
  }
  return pdu::ResponseFlag::able_to_comply;
}

std::vector<std::size_t> Node::addressed(std::uint16_t entity, bool held) const {
  std::vector<std::size_t> found;
  const dyn::Fleet& fleet = flight_.fleet();
  for (std::size_t i = 0; i < fleet.size(); ++i) {
    if (fleet.held(i) != held) continue;
    const std::uint16_t number = announcer_.pdu(i).entity_id.entity;
    if (entity == pdu::kAllIdNumbers || entity == number ||
        (entity == pdu::kNoIdNumber && held && found.empty())) {
      found.push_back(i);
    }
  }
  return found;
}

std::string Node::refusal_reason(std::uint16_t entity, bool create) const {
  if (entity == pdu::kNoIdNumber && !create) {
    return "a removal names the aircraft (entity 0 is the application)";
  }
  if (entity == pdu::kNoIdNumber || entity == pdu::kAllIdNumbers) {
    return create ? "none of this node's aircraft is held (in reserve or removed)"
                  : "none of this node's aircraft is in the exercise";
  }
  const std::string aircraft = "aircraft " + std::to_string(entity);
  if (addressed(entity, !create).empty()) return "this node has no " + aircraft;
  return create ? aircraft + " is in the exercise already"
                : aircraft + " is not in the exercise (held in reserve, or removed already)";
}

template <class Request>
pdu::ResponseFlag Node::create_or_remove(const Request& request, const std::string& from,
                                         double unix_s) {
  constexpr bool create = std::is_same_v<Request, pdu::CreateEntity>;
  const std::string asker = dis::application_text(request.originating_id);
  const std::vector<std::size_t> chosen = addressed(request.receiving_id.entity, create);
  if (chosen.empty()) {
    if (refusal_log_.allow(unix_s)) {
      spdlog::warn(
          "{} entity {} from {} ({}): {}; unable to comply ({} more since the last report)",
          create ? "create" : "remove", pdu::to_string(request.receiving_id), asker, from,
          refusal_reason(request.receiving_id.entity, create), refusal_log_.held_back());
    }
    return pdu::ResponseFlag::unable_to_comply;
  }
  for (const std::size_t i : chosen) {
    const pdu::EntityId& id = announcer_.pdu(i).entity_id;
    if constexpr (create) {
      flight_.restart(i);
      announcer_.restart(i);
      battle_.restore(i);
      ++counters_.entities_created;
    } else {
      // its last word: deactivated, where it is
      send(i, announcer_.deactivate(i, dis::ecef_truth(snapshots_[i], plane_, unix_s)), unix_s);
      flight_.fleet().hold(i);
      ++counters_.entities_removed;
    }
    place_own(i);
    spdlog::info("aircraft {} \"{}\" {} by {} ({})", id.entity,
                 config::printable(announcer_.pdu(i).marking.text()),
                 create ? "created (at its initial state)" : "removed", asker, from);
    if (logs_) {
      logs_->event(unix_s, create ? EventKind::created : EventKind::removed, id, 0, {},
                   request.originating_id);
    }
  }
  return pdu::ResponseFlag::able_to_comply;
}

void Node::freeze(pdu::FrozenBehavior behavior, double unix_s) {
  freeze_.behavior = behavior;
  if (freeze_.frozen) return;
  freeze_.frozen = true;
  freeze_.since_unix_s = unix_s;
  ++freeze_.freezes;
  set_views_frozen(true);
}

void Node::resume(double unix_s) {
  const double frozen_s = unix_s - freeze_.since_unix_s;
  freeze_.frozen_s += frozen_s;
  freeze_.frozen = false;
  table_.hold(frozen_s);
  set_views_frozen(false);
}

void Node::set_views_frozen(bool frozen) {
  announcer_.set_frozen(frozen);
  battle_.set_frozen(frozen);
  seat_view_.set_frozen(frozen);
  if (world_view_) world_view_->set_frozen(frozen);
}

void Node::acknowledge(const pdu::PduHeader& request, const pdu::EntityId& asker,
                       pdu::AcknowledgeFlag flag, pdu::ResponseFlag response,
                       std::uint32_t request_id, double unix_s) {
  const pdu::Acknowledge ack =
      dis::acknowledgement(request, pdu::simulation_address(network_.site, network_.application),
                           asker, flag, response, request_id);
  std::array<std::byte, pdu::kAcknowledgeSize> bytes{};
  pdu::encode_acknowledge(ack, bytes);
  if (transport_.send(bytes)) {
    ++counters_.send_errors;
    if (logs_) logs_->event(unix_s, EventKind::send_error, asker, bytes.size());
    return;
  }
  ++counters_.acknowledgements_sent;
}

bool Node::send(std::size_t i, std::span<const std::byte> pdu, double unix_s) {
  if (!interest_) return send(announcer_.pdu(i).entity_id, pdu, unix_s);
  // to the group of its cell, and after a crossing to the group it left too, so that the nodes
  // on either side see it go
  const std::uint32_t group = group_of(i);
  const std::optional<std::uint32_t> left = std::exchange(sent_group_[i], group);
  const pdu::EntityId& id = announcer_.pdu(i).entity_id;
  bool sent = send(id, pdu, unix_s, group);
  if (left && *left != group) sent = send(id, pdu, unix_s, *left) && sent;
  if (!sent) sent_group_[i] = left;  // judged again at the next frame
  return sent;
}

std::uint32_t Node::group_of(std::size_t i) const {
  const CellGroups& cells = interest_->cells();
  return cells.group_of(cells.cell_of(flight_.fleet().state(i).position_ned_m));
}

void Node::update_interest(double unix_s) {
  // the cells around the aircraft in the exercise
  interest_positions_.clear();
  const dyn::Fleet& fleet = flight_.fleet();
  for (std::size_t i = 0; i < fleet.size(); ++i) {
    if (!fleet.held(i)) interest_positions_.push_back(fleet.state(i).position_ned_m);
  }
  interest_->update(interest_positions_, joins_, leaves_);
  for (const std::uint32_t group : leaves_) {
    transport_.leave(group);
    ++area_.leaves;
    if (logs_) logs_->group_event(unix_s, EventKind::group_left, group);
  }
  std::size_t refused = 0;
  for (const std::uint32_t group : joins_) {
    if (const std::error_code error = transport_.join(group)) {
      // not held: tried again at the next update
      interest_->forget(group);
      ++area_.join_failures;
      ++refused;
      if (join_log_.allow(unix_s)) {
        spdlog::error(
            "area of interest: cannot join {} on {}: {}; the aircraft of its cell are not heard "
            "(each socket holds {} groups, net.ipv4.igmp_max_memberships; {} sockets hold {}) "
            "({} more since the last report)",
            boost::asio::ip::address_v4(group).to_string(), network_.transport.interface,
            error.message(), transport_.membership_limit(), transport_.receiving_sockets(),
            transport_.groups_held(), join_log_.held_back());
      }
      continue;
    }
    ++area_.joins;
    if (logs_) logs_->group_event(unix_s, EventKind::group_joined, group);
  }
  area_.held_max = std::max(area_.held_max, transport_.groups_held());
  if (joins_.size() > refused || !leaves_.empty()) {
    spdlog::info("area of interest: joined {}, left {}: {} cell groups held on {} sockets",
                 joins_.size() - refused, leaves_.size(), transport_.groups_held(),
                 transport_.receiving_sockets());
  }
}

bool Node::send(const pdu::EntityId& id, std::span<const std::byte> pdu, double unix_s,
                std::optional<std::uint32_t> group) {
  if (group ? transport_.send_to(pdu, *group) : transport_.send(pdu)) {
    ++counters_.send_errors;
    if (logs_) logs_->event(unix_s, EventKind::send_error, id, pdu.size());
    return false;
  }
  ++counters_.pdus_sent;
  counters_.bytes_sent += pdu.size();
  if (logs_) logs_->event(unix_s, EventKind::sent, id, pdu.size());
  return true;
}

void Node::deactivate(double unix_s) {
  // the last word of each aircraft: a full buffer gets a little time to drain, not a loss
  constexpr int kTries = 20;
  constexpr auto kWait = std::chrono::milliseconds(10);
  const dyn::Fleet& fleet = flight_.fleet();
  for (std::size_t i = 0; i < fleet.size(); ++i) {
    if (fleet.held(i)) continue;  // never announced, or already deactivated
    const std::span<const std::byte> pdu =
        announcer_.deactivate(i, dis::ecef_truth(fleet.snapshot(i), plane_, unix_s));
    for (int attempt = 1; !send(i, pdu, unix_s) && attempt < kTries; ++attempt) {
      transport_.wait_writable(kWait);
    }
  }
  battle_.deactivate(unix_s, outbox_);
  for (const battle::Outgoing& o : outbox_) {
    for (int attempt = 1; !send(o.about, o.bytes, unix_s) && attempt < kTries; ++attempt) {
      transport_.wait_writable(kWait);
    }
  }
  outbox_.clear();
  if (logs_) logs_->end_frame();
}

RemoteRecord& Node::record(const dis::RemoteEntity& e, double unix_s) {
  // the history is bounded too: past 4 entity limits, a newcomer is summarised in a spare record
  auto found = history_.find(pdu::entity_key(e.id));
  if (found == history_.end() && history_.size() >= 4 * network_.entity_limit) {
    ++history_overflow_;
    spare_record_ = {};
    return spare_record_;
  }
  RemoteRecord& r = found != history_.end() ? found->second : history_[pdu::entity_key(e.id)];
  if (r.pdus == 0) r.first_seen_unix_s = unix_s;
  r.id = e.id;
  r.marking = std::string(e.marking.text());
  r.pdus = r.earlier_pdus + e.pdus;
  r.last_seen_unix_s = table_.last_heard_unix_s(e);
  r.error = combined(r.earlier_error, e.error);
  r.state = "present";
  return r;
}

void Node::note_left(const dis::RemoteEntity& e, double unix_s, const char* state) {
  RemoteRecord& r = record(e, unix_s);
  r.state = state;
  // should it come back, its next stay adds to this one
  r.earlier_pdus = r.pdus;
  r.earlier_error = r.error;
  if (left_log_.allow(unix_s)) {
    spdlog::info("left ({}): {}:{}:{} \"{}\" ({} more since the last report)", state, e.id.site,
                 e.id.application, e.id.entity, config::printable(e.marking.text()),
                 left_log_.held_back());
  }
  if (logs_) logs_->event(unix_s, EventKind::left, e.id, 0);
}

void Node::finish(double unix_s) {
  // what the throttled log lines held back since their last report
  const std::pair<const char*, const LogThrottle*> throttled[] = {
      {"malformed datagram", &malformed_log_},
      {"identity conflict", &conflict_log_},
      {"future timestamp", &future_log_},
      {"joined", &joined_log_},
      {"left", &left_log_},
      {"fire", &fire_log_},
      {"unable to comply", &refusal_log_},
      {"cannot join", &join_log_}};
  for (const auto& [kind, log] : throttled) {
    if (log->pending() > 0) spdlog::info("{} more \"{}\" lines not logged", log->pending(), kind);
  }
  transport_.update_drop_count();
  counters_.dropped = transport_.counters().datagrams_dropped;
  for (const dis::RemoteEntity& e : table_.entities()) record(e, unix_s);
  if (render_) {
    render_->finish();
    spdlog::info("rendered {} frames, skipped {}", render_->frames_written(),
                 render_->frames_skipped());
  }
  if (!logs_) return;

  // the summary is written even when a log failed, then the failure is reported
  std::string log_failure;
  try {
    logs_->close();
  } catch (const RunError& e) {
    log_failure = e.what();
  }
  write_summary(logs_->dir() / "summary.json", unix_s);
  if (!log_failure.empty()) throw RunError(log_failure);
}

Json Node::summary(double unix_s, HistoryRange range) const {
  using json = Json;  // keys in the order written
  const NodeCounters& c = counters_;
  json summary = {
      {"site", network_.site},
      {"application", network_.application},
      {"exercise_id", network_.exercise_id},
      {"start_unix_s", start_unix_s_},
      {"end_unix_s", unix_s},
      {"duration_s", unix_s - start_unix_s_},
      {"frames", c.frames},
      {"late_frames", c.late_frames},
      {"frames_skipped", c.frames_skipped},
      {"pdus_sent", c.pdus_sent},
      {"bytes_sent", c.bytes_sent},
      {"send_errors", c.send_errors},
      {"pdus_received", c.pdus_received},
      {"bytes_received", c.bytes_received},
      {"malformed", c.malformed},
      {"dropped", c.dropped},
      {"refused", c.refused},
      {"foreign", c.foreign},
      {"other_pdu_types", c.other_pdu_types},
      {"own", c.own},
      {"identity_conflicts", c.identity_conflicts},
      {"duplicates", c.duplicates},
      {"stale", c.stale},
      {"future_timestamps", c.future_timestamps},
      {"bad_entity_ids", c.bad_entity_ids},
      {"entities_seen", history_.size() + history_overflow_},
      {"entities_present", table_.size()},
      {"management_requests", c.management_requests},
      {"acknowledgements_sent", c.acknowledgements_sent},
      {"updates_ignored_frozen", c.updates_ignored_frozen},
      {"interactions_received", c.interactions_received},
  };
  // the battle: shots, detonations, damage and collisions
  const battle::BattleCounters& b = battle_.counters();
  summary["battle"] = {{"shots", b.shots},
                       {"missiles_fired", b.missiles_fired},
                       {"bursts_fired", b.bursts_fired},
                       {"rounds_fired", b.rounds_fired},
                       {"detonations_sent", b.detonations_sent},
                       {"detonations_received", b.detonations_received},
                       {"hits_taken", b.hits_taken},
                       {"destroyed", b.destroyed},
                       {"collisions", b.collisions},
                       {"detonations_not_ours", b.detonations_not_ours}};
  // simulation management: frozen now or not, for how long in all, and why the run ended
  const double frozen_now_s = freeze_.frozen && started_ ? unix_s - freeze_.since_unix_s : 0;
  summary["management"] = {
      {"frozen", freeze_.frozen},
      {"freezes", freeze_.freezes},
      {"frozen_s", freeze_.frozen_s + frozen_now_s},
      {"entities_created", counters_.entities_created},
      {"entities_removed", counters_.entities_removed},
      {"ended_by", freeze_.stopped_by ? json(*freeze_.stopped_by) : json(nullptr)}};
  // area of interest: the cell groups held, now and at most, and their comings and goings
  summary["area_of_interest"] = nullptr;
  if (interest_) {
    summary["area_of_interest"] = {{"groups_joined", transport_.groups_held()},
                                   {"groups_joined_max", area_.held_max},
                                   {"joins", area_.joins},
                                   {"leaves", area_.leaves},
                                   {"join_failures", area_.join_failures},
                                   {"receiving_sockets", transport_.receiving_sockets()}};
  }
  if (render_) {
    summary["frames_rendered"] = render_->frames_written();
    summary["frames_render_skipped"] = render_->frames_skipped();
  }

  // what the logs wrote and what they could not, per file
  if (logs_) {
    const LogCounts logs = logs_->counts();
    json& log = summary["log"];
    log["bytes_written"] = logs.bytes_written;
    for (std::size_t f = 0; f < kLogFileNames.size(); ++f) {
      log["files"][kLogFileNames[f]] = {{"rows_written", logs.written[f]},
                                        {"rows_dropped_queue_full", logs.dropped_queue_full[f]},
                                        {"rows_dropped_limit", logs.dropped_limit[f]},
                                        {"rows_dropped_write_error", logs.dropped_write_error[f]}};
    }
  }

  json& reasons = summary["send_reasons"];
  reasons = json::object();
  for (std::size_t r = 1; r < announcer_.reasons().size(); ++r) {
    reasons[dyn::to_string(static_cast<dyn::SendReason>(r))] = announcer_.reasons()[r];
  }
  json& local = summary["local"];
  local = json::array();
  for (std::size_t i = 0; i < announcer_.size(); ++i) {
    const pdu::EntityState& pdu = announcer_.pdu(i);
    const dyn::GroundContact& g = flight_.fleet().ground_contact(i);
    json ground = nullptr;
    if (g.touchdown != dyn::Touchdown::none) {
      ground = {
          {"touchdown", g.touchdown == dyn::Touchdown::crashed ? "crashed" : "landed"},
          {"fleet_time_s", g.time_s},
          {"descent_rate_mps", g.descent_rate_mps},
          {"position_ned_m", {g.position_ned_m.x(), g.position_ned_m.y(), g.position_ned_m.z()}}};
    }
    const std::optional<int> rounds = battle_.rounds_left(i), missiles = battle_.missiles_left(i);
    local.push_back({{"entity", pdu.entity_id.entity},
                     {"marking", json_bytes(pdu.marking.text())},
                     {"present", !flight_.fleet().held(i)},
                     {"pdus_sent", announcer_.sent(i)},
                     {"ground", ground},
                     {"damage", battle::to_string(battle_.damage(i))},
                     {"rounds_left", rounds ? json(*rounds) : json(nullptr)},
                     {"missiles_left", missiles ? json(*missiles) : json(nullptr)}});
  }
  json& remote = summary["remote"];
  remote = json::array();
  auto first = history_.begin();
  std::advance(first, std::min(range.offset, history_.size()));
  std::size_t taken = 0;
  for (auto it = first; it != history_.end() && taken < range.limit; ++it, ++taken) {
    const RemoteRecord& r = it->second;
    remote.push_back({{"site", r.id.site},
                      {"application", r.id.application},
                      {"entity", r.id.entity},
                      {"marking", json_bytes(r.marking)},
                      {"state", r.state},
                      {"pdus", r.pdus},
                      {"first_seen_unix_s", r.first_seen_unix_s},
                      {"last_seen_unix_s", r.last_seen_unix_s},
                      {"dr_error",
                       {{"samples", r.error.samples},
                        {"position_rms_m", r.error.rms_position_m()},
                        {"position_max_m", r.error.max_position_m},
                        {"orientation_rms_deg", r.error.rms_orientation_rad() * kDegPerRad},
                        {"orientation_max_deg", r.error.max_orientation_rad * kDegPerRad}}}});
  }

  return summary;
}

void Node::write_summary(const std::filesystem::path& path, double unix_s) const {
  // strict JSON: a non-finite number (a peer's absurd report) is written as null
  std::ofstream out(path);
  out << summary(unix_s).dump(2, ' ', true) << '\n';
  out.close();
  if (!out) throw RunError(path.string() + ": cannot write the summary");
}

std::vector<SeatAircraft> Node::aircraft() const {
  std::vector<SeatAircraft> list;
  for (std::size_t i = 0; i < flight_.fleet().size(); ++i) {
    const dyn::InitialState& initial = flight_.setup(i).initial;
    list.push_back({.id = announcer_.pdu(i).entity_id,
                    .scene_id = static_cast<std::uint64_t>(initial.id),
                    .piloted = initial.status == dyn::FlightStatus::piloted});
  }
  return list;
}

void Node::fly(std::size_t i, const PilotInput& input) {
  const dyn::Controls now = flight_.fleet().controls(i);
  flight_.set_live_controls(i, dyn::Controls{.elevator = input.elevator,
                                             .aileron = input.aileron,
                                             .rudder = input.rudder,
                                             .throttle = input.throttle.value_or(now.throttle)});
}

void Node::release(std::size_t i) {
  flight_.set_live_controls(i, std::nullopt);
}

void Node::fire(std::size_t i, config::Weapon weapon) {
  battle_.fire(i, weapon);
}

void Node::snapshot(double unix_s, const SeatDetail& detail, SeatSnapshot& world) {
  seat_view_.take(flight_.fleet().time_s(), unix_s, flight_, announcer_, table_, plane_, battle_,
                  detail, world);
}

}  // namespace disnode::node
