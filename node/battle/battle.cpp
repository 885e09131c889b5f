#include "node/battle/battle.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

#include "dis/dis_mapping.hpp"
#include "dynamics/atmosphere.hpp"
#include "dynamics/dead_reckoning.hpp"
#include "pdu/timestamp.hpp"
#include "render/snapshot.hpp"

namespace disnode::battle {

namespace {

using dis::from_wire;
using dis::to_wire_f32;
using dis::to_wire_f64;

// The attitude of a body whose nose points along v (wings level about it).
Eigen::Quaterniond along(const Eigen::Vector3d& v) {
  return Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitX(), v.normalized());
}

// The nose of an attitude: body x in NED.
Eigen::Vector3d nose(const Eigen::Quaterniond& attitude) {
  return attitude * Eigen::Vector3d::UnitX();
}

// Gravity in NED: down.
const Eigen::Vector3d kGravityNed{0, 0, dyn::kGravityMps2};

// The fastest entity the collision test looks out for, m/s (a missile at Mach 4).
constexpr double kFastestMps = 1400;

// A gun round's path is followed in steps of this, s.
constexpr double kRoundStepS = 0.01;

Damage worse(Damage a, Damage b) {
  return static_cast<Damage>(std::max(static_cast<std::uint8_t>(a), static_cast<std::uint8_t>(b)));
}

}  // namespace

std::string_view to_string(Damage damage) {
  switch (damage) {
    case Damage::none:
      return "none";
    case Damage::slight:
      return "slight";
    case Damage::moderate:
      return "moderate";
    case Damage::destroyed:
      return "destroyed";
  }
  return "?";
}

std::uint32_t appearance_bits(Damage damage) {
  const auto level = static_cast<std::uint32_t>(damage);
  std::uint32_t bits = level << 3;
  if (damage == Damage::moderate) bits |= std::uint32_t{1} << 5;  // smoke from the platform
  if (damage == Damage::destroyed) {
    bits |= (std::uint32_t{2} << 5) | (std::uint32_t{1} << 15);  // engine smoke, flaming
  }
  return bits;
}

Battle::Battle(const config::Exercise& exercise, std::span<const config::AircraftSetup> aircraft,
               const dyn::TangentPlane& plane, const BattleSettings& settings)
    : exercise_(exercise), plane_(plane), settings_(settings) {
  for (const config::AircraftSetup& setup : aircraft) {
    Aircraft& a = aircraft_.emplace_back();
    const config::Specification* spec = exercise.find_specification(setup.initial.type);
    a.weapons = spec != nullptr ? &spec->weapons : nullptr;
    a.id = {settings.site, settings.application, static_cast<std::uint16_t>(setup.initial.id)};
    a.entity_type = setup.entity_type;
    a.marking = setup.marking;
  }
  for (std::size_t i = 0; i < aircraft_.size(); ++i) restore(i);
}

void Battle::restore(std::size_t i) {
  Aircraft& a = aircraft_[i];
  a.rounds = a.weapons != nullptr && a.weapons->gun ? a.weapons->gun->rounds : 0;
  a.missiles = a.weapons != nullptr && a.weapons->missile ? a.weapons->missile->count : 0;
  a.damage = Damage::none;
  a.previous_ned_m.reset();
  std::erase_if(collided_, [&](const auto& c) { return std::get<0>(c) == i; });
}

void Battle::fire(std::size_t i, config::Weapon weapon, std::string target) {
  orders_.push_back({i, weapon, std::move(target)});
}

std::optional<int> Battle::rounds_left(std::size_t i) const {
  const Aircraft& a = aircraft_[i];
  if (a.weapons == nullptr || !a.weapons->gun) return std::nullopt;
  return a.rounds;
}

std::optional<int> Battle::missiles_left(std::size_t i) const {
  const Aircraft& a = aircraft_[i];
  if (a.weapons == nullptr || !a.weapons->missile) return std::nullopt;
  return a.missiles;
}

std::vector<MissileView> Battle::missiles() const {
  std::vector<MissileView> views;
  views.reserve(missiles_.size());
  for (const Missile& m : missiles_) {
    views.push_back({.id = m.id,
                     .speed_mps = m.kinematics.velocity_mps.norm(),
                     .pdus = m.announcer.sent(0),
                     .force_id = m.announcer.pdu(0).force_id,
                     .entity_type = m.spec->entity_type,
                     .position_ned_m = m.kinematics.position_m,
                     .attitude = along(m.kinematics.velocity_mps)});
  }
  return views;
}

void Battle::frame(double unix_s, double dt_s, std::span<const Own> own,
                   const dis::EntityTable& table, std::vector<Outgoing>& out,
                   std::vector<Report>& reports) {
  // the shots asked for since the last frame; a destroyed aircraft fires nothing
  for (const Order& order : std::exchange(orders_, {})) {
    if (aircraft_[order.aircraft].damage == Damage::destroyed || !own[order.aircraft].flying) {
      continue;
    }
    if (order.weapon == config::Weapon::missile) {
      fire_missile(order, unix_s, own, table, out, reports);
    } else {
      fire_gun(order, unix_s, dt_s, own, table, out, reports);
    }
  }

  // missiles in flight; those that detonated leave
  for (std::size_t k = 0; k < missiles_.size();) {
    if (fly(missiles_[k], unix_s, dt_s, own, table, out, reports)) {
      missiles_.erase(missiles_.begin() + static_cast<std::ptrdiff_t>(k));
    } else {
      ++k;
    }
  }

  // gun rounds reaching what they hit
  std::stable_sort(arrivals_.begin(), arrivals_.end(),
                   [](const Arrival& a, const Arrival& b) { return a.unix_s < b.unix_s; });
  while (!arrivals_.empty() && arrivals_.front().unix_s <= unix_s) {
    Arrival arrival = std::move(arrivals_.front());
    arrivals_.erase(arrivals_.begin());
    send(arrival.detonation, out);
    const pdu::Detonation& d = arrival.detonation;
    reports.push_back({.kind = Report::Kind::detonation,
                       .id = d.firing_entity_id,
                       .other = d.target_entity_id,
                       .event = d.event_id,
                       .weapon = config::Weapon::gun,
                       .result = d.result});
    explosions_.push_back({plane_.ned_from_ecef(from_wire(d.location_ecef_m)), unix_s, 3});
    if (arrival.own_target && own[*arrival.own_target].present) {
      take_detonation(*arrival.own_target, d, from_wire(d.location_entity_m).norm(), reports);
    }
  }

  check_collisions(unix_s, dt_s, own, table, out, reports);
  for (std::size_t i = 0; i < own.size(); ++i) aircraft_[i].previous_ned_m = own[i].position_ned_m;
  forget(unix_s);
}

bool Battle::armed(const Order& order, const Own& shooter, std::vector<Report>& reports) const {
  const bool missile = order.weapon == config::Weapon::missile;
  const std::optional<int> left =
      missile ? missiles_left(order.aircraft) : rounds_left(order.aircraft);
  if (left.value_or(0) > 0) return true;
  reports.push_back({.kind = Report::Kind::empty,
                     .aircraft = order.aircraft,
                     .id = shooter.id,
                     .weapon = order.weapon});
  return false;
}

void Battle::fire_missile(const Order& order, double unix_s, std::span<const Own> own,
                          const dis::EntityTable& remote, std::vector<Outgoing>& out,
                          std::vector<Report>& reports) {
  Aircraft& a = aircraft_[order.aircraft];
  const Own& shooter = own[order.aircraft];
  if (!armed(order, shooter, reports)) return;
  const config::MissileSpec& spec = *a.weapons->missile;

  // the seeker: the nearest aircraft of another force within its cone and range (the one
  // named, if one is)
  const Eigen::Vector3d ahead = nose(shooter.attitude);
  const double cos_cone = std::cos(spec.seeker_half_angle_rad);
  std::optional<Target> target;
  Eigen::Vector3d target_ned_m = Eigen::Vector3d::Zero();
  double nearest_m = spec.seeker_range_m;
  const auto consider = [&](const pdu::EntityId& id, std::optional<std::size_t> own_index,
                            std::uint8_t force, const pdu::EntityType& type,
                            std::string_view marking, const Eigen::Vector3d& at) {
    if (force == shooter.force_id || type.kind != pdu::kPlatformKind ||
        type.domain != pdu::kAirDomain) {
      return;
    }
    if (!order.target.empty() && marking != order.target) return;
    const Eigen::Vector3d los = at - shooter.position_ned_m;
    const double range = los.norm();
    if (range > nearest_m || range <= 0 || los.dot(ahead) < cos_cone * range) return;
    nearest_m = range;
    target = Target{id, own_index};
    target_ned_m = at;
  };
  for (const dis::RemoteEntity& e : remote.entities()) {
    consider(e.id, std::nullopt, e.force_id, e.entity_type, e.marking.text(),
             plane_.ned_from_ecef(remote.track_of(e).location_ecef_m()));
  }
  for (std::size_t j = 0; j < own.size(); ++j) {
    if (j == order.aircraft || !own[j].flying || aircraft_[j].damage == Damage::destroyed) continue;
    consider(own[j].id, j, own[j].force_id, aircraft_[j].entity_type, aircraft_[j].marking,
             own[j].position_ned_m);
  }
  if (!target) {
    reports.push_back({.kind = Report::Kind::no_lock,
                       .aircraft = order.aircraft,
                       .id = shooter.id,
                       .weapon = config::Weapon::missile});
    return;
  }
  --a.missiles;

  // launched from just ahead of the nose, along it, at the missile's speed
  const pdu::EntityId id = next_munition_id(own);
  Missile m{.id = id,
            .event = next_event(),
            .shooter = order.aircraft,
            .shooter_id = shooter.id,
            .target = *target,
            .spec = &spec,
            .kinematics = {},
            .target_ned_m = target_ned_m,
            .target_velocity_ned_mps = Eigen::Vector3d::Zero(),
            .flown_s = 0,
            .announcer =
                dis::Announcer(std::array{dis::LocalEntity{.entity_id = id,
                                                           .entity_type = spec.entity_type,
                                                           .force_id = shooter.force_id,
                                                           .marking = std::string(kMissileMarking),
                                                           .algorithm = dyn::DrAlgorithm::fpw}},
                               {.protocol_version = settings_.protocol_version,
                                .exercise_id = settings_.exercise_id,
                                .send_policy = settings_.send_policy})};
  m.announcer.set_frozen(frozen_);
  m.kinematics.position_m = shooter.position_ned_m + ahead * (shooter.radius_m + 2);
  m.kinematics.velocity_mps = ahead * spec.speed_mps;

  pdu::Fire fire = stamped(pdu::Fire{}, unix_s);
  fire.firing_entity_id = shooter.id;
  fire.target_entity_id = target->id;
  fire.munition_id = m.id;
  fire.event_id = m.event;
  fire.location_ecef_m = to_wire_f64(plane_.ecef_from_ned(m.kinematics.position_m));
  fire.burst = {.munition = spec.entity_type,
                .warhead = kWarheadHighExplosiveBlastFragmentation,
                .fuse = kFuseProximityInfrared,
                .quantity = 1,
                .rate_rpm = 0};
  fire.velocity_ecef_mps = to_wire_f32(plane_.ecef_vector_from_ned(m.kinematics.velocity_mps));
  fire.range_m = static_cast<float>(nearest_m);
  send(fire, out);
  ++counters_.shots;
  ++counters_.missiles_fired;
  reports.push_back({.kind = Report::Kind::fired,
                     .aircraft = order.aircraft,
                     .id = shooter.id,
                     .other = target->id,
                     .event = m.event,
                     .weapon = config::Weapon::missile,
                     .miss_m = nearest_m});
  missiles_.push_back(std::move(m));
}

void Battle::fire_gun(const Order& order, double unix_s, double dt_s, std::span<const Own> own,
                      const dis::EntityTable& remote, std::vector<Outgoing>& out,
                      std::vector<Report>& reports) {
  Aircraft& a = aircraft_[order.aircraft];
  const Own& shooter = own[order.aircraft];
  if (!armed(order, shooter, reports)) return;
  const config::GunSpec& gun = *a.weapons->gun;
  const int rounds = std::min(config::kRoundsPerBurst, a.rounds);
  a.rounds -= rounds;
  const double interval_s = 60.0 / gun.rate_rpm;
  const double flight_s = gun.range_m / gun.muzzle_speed_mps;
  const Eigen::Vector3d ahead = nose(shooter.attitude);
  const Eigen::Vector3d muzzle = shooter.position_ned_m + ahead * shooter.radius_m;
  const Eigen::Vector3d round_velocity = shooter.velocity_ned_mps + ahead * gun.muzzle_speed_mps;
  const pdu::EventId event = next_event();
  const pdu::BurstDescriptor burst{
      .munition = kGunRoundType,
      .warhead = kWarheadHighExplosiveIncendiary,
      .fuse = kFuseContact,
      .quantity = static_cast<std::uint16_t>(rounds),
      .rate_rpm = static_cast<std::uint16_t>(std::min(gun.rate_rpm, 65535.0))};

  // what could be in the rounds' way: every entity within reach, straight-line dead reckoning
  struct Candidate {
    Placed placed;
    Eigen::Vector3d velocity_ned_mps;
    std::optional<std::size_t> own;
    int hits = 0;
    double first_hit_s = 0;
    Eigen::Vector3d hit_relative_ned_m = Eigen::Vector3d::Zero();
  };
  std::vector<Candidate> candidates;
  const double reach_m = gun.range_m + (kFastestMps + shooter.velocity_ned_mps.norm()) * flight_s;
  for (const dis::RemoteEntity& e : remote.entities()) {
    const Eigen::Vector3d at = plane_.ned_from_ecef(remote.track_of(e).location_ecef_m());
    if ((at - shooter.position_ned_m).norm() > reach_m) continue;
    if (const auto placed = place(remote, e, dt_s)) {
      candidates.push_back(
          {*placed, (placed->now_ned_m - placed->before_ned_m) / dt_s, std::nullopt});
    }
  }
  for (std::size_t j = 0; j < own.size(); ++j) {
    if (j == order.aircraft || !own[j].flying) continue;
    if ((own[j].position_ned_m - shooter.position_ned_m).norm() > reach_m) continue;
    candidates.push_back({Placed{.id = own[j].id,
                                 .now_ned_m = own[j].position_ned_m,
                                 .before_ned_m = own[j].position_ned_m,
                                 .attitude = own[j].attitude,
                                 .radius_m = own[j].radius_m},
                          own[j].velocity_ned_mps, j});
  }

  // each round along its ballistic path, against each candidate's straight line
  for (int k = 0; k < rounds; ++k) {
    const double fired_s = k * interval_s;
    const Eigen::Vector3d from = muzzle + shooter.velocity_ned_mps * fired_s;
    for (Candidate& c : candidates) {
      const auto relative = [&](double tau) {
        const Eigen::Vector3d target = c.placed.now_ned_m + c.velocity_ned_mps * (fired_s + tau);
        return Eigen::Vector3d(target -
                               dyn::ballistic_position(from, round_velocity, kGravityNed, tau));
      };
      Eigen::Vector3d r_start = relative(0);
      for (double tau = 0; tau < flight_s; tau += kRoundStepS) {
        const double next = std::min(tau + kRoundStepS, flight_s);
        const Eigen::Vector3d r_end = relative(next);
        const dyn::Approach approach = dyn::closest_approach(r_start, r_end);
        if (approach.distance_m <= c.placed.radius_m) {
          if (c.hits++ == 0) {
            c.first_hit_s = fired_s + tau + approach.fraction * (next - tau);
            c.hit_relative_ned_m = -(r_start + approach.fraction * (r_end - r_start));
          }
          break;
        }
        r_start = r_end;
      }
    }
  }

  pdu::Fire fire = stamped(pdu::Fire{}, unix_s);
  fire.firing_entity_id = shooter.id;
  fire.munition_id = pdu::kNoEntity;
  fire.event_id = event;
  fire.location_ecef_m = to_wire_f64(plane_.ecef_from_ned(muzzle));
  fire.burst = burst;
  fire.velocity_ecef_mps = to_wire_f32(plane_.ecef_vector_from_ned(round_velocity));
  fire.range_m = static_cast<float>(gun.range_m);
  send(fire, out);
  ++counters_.shots;
  ++counters_.bursts_fired;
  counters_.rounds_fired += static_cast<std::uint64_t>(rounds);
  reports.push_back({.kind = Report::Kind::fired,
                     .aircraft = order.aircraft,
                     .id = shooter.id,
                     .event = event,
                     .weapon = config::Weapon::gun});
  bursts_.push_back({muzzle, round_velocity, unix_s, rounds, interval_s, flight_s});

  // a Detonation for each entity hit, when its first round arrives; one at the burst's end if
  // none was
  bool hit_any = false;
  for (const Candidate& c : candidates) {
    if (c.hits == 0) continue;
    hit_any = true;
    pdu::Detonation d;
    d.firing_entity_id = shooter.id;
    d.target_entity_id = c.placed.id;
    d.munition_id = pdu::kNoEntity;
    d.event_id = event;
    d.velocity_ecef_mps = to_wire_f32(plane_.ecef_vector_from_ned(round_velocity));
    const Eigen::Vector3d target_then = c.placed.now_ned_m + c.velocity_ned_mps * c.first_hit_s;
    d.location_ecef_m = to_wire_f64(plane_.ecef_from_ned(target_then + c.hit_relative_ned_m));
    d.burst = burst;
    d.burst.quantity = static_cast<std::uint16_t>(c.hits);
    d.location_entity_m = to_wire_f32(c.placed.attitude.conjugate() * c.hit_relative_ned_m);
    d.result = pdu::DetonationResult::entity_impact;
    arrivals_.push_back({unix_s + c.first_hit_s, d, c.own});
  }
  if (!hit_any) {
    const double last_s = (rounds - 1) * interval_s + flight_s;
    pdu::Detonation d;
    d.firing_entity_id = shooter.id;
    d.munition_id = pdu::kNoEntity;
    d.event_id = event;
    d.velocity_ecef_mps = to_wire_f32(plane_.ecef_vector_from_ned(round_velocity));
    d.location_ecef_m = to_wire_f64(plane_.ecef_from_ned(
        dyn::ballistic_position(muzzle + shooter.velocity_ned_mps * (last_s - flight_s),
                                round_velocity, kGravityNed, flight_s)));
    d.burst = burst;
    d.result = pdu::DetonationResult::none;
    arrivals_.push_back({unix_s + last_s, d, std::nullopt});
  }
}

bool Battle::fly(Missile& m, double unix_s, double dt_s, std::span<const Own> own,
                 const dis::EntityTable& remote, std::vector<Outgoing>& out,
                 std::vector<Report>& reports) {
  // where the target is now and was a frame ago; a target that left goes on in a straight line
  Eigen::Vector3d before = m.target_ned_m.value_or(Eigen::Vector3d::Zero());
  Eigen::Vector3d now = before + m.target_velocity_ned_mps * dt_s;
  if (m.target.own) {
    now = own[*m.target.own].position_ned_m;
  } else if (const dis::RemoteEntity* target = remote.find(m.target.id)) {
    if (const auto placed = place(remote, *target, dt_s)) {
      now = placed->now_ned_m;
      before = placed->before_ned_m;
    }
  }
  m.target_velocity_ned_mps = (now - before) / dt_s;
  m.target_ned_m = now;

  const Eigen::Vector3d from = m.kinematics.position_m;
  dyn::guide(
      m.kinematics, now, m.target_velocity_ned_mps,
      {.navigation_constant = 4, .max_acceleration_mps2 = m.spec->turn_limit_g * dyn::kGravityMps2},
      dt_s);
  m.flown_s += dt_s;
  const Eigen::Vector3d to = m.kinematics.position_m;

  // the fuze over the whole frame: within its distance, at the closest approach once the
  // missile has passed it (not while it is still closing at the frame's end, unless its flight
  // ends there); then the ground, then the end of its flight
  const dyn::Approach approach = dyn::closest_approach(before - from, now - to);
  const bool ending = m.flown_s >= m.spec->flight_time_s;
  if (approach.distance_m <= m.spec->fuze_m && (approach.fraction < 1 || ending)) {
    detonate(m, from + approach.fraction * (to - from),
             pdu::DetonationResult::entity_proximate_detonation, approach.distance_m, unix_s, own,
             out, reports);
    return true;
  }
  if (to.z() >= 0) {
    const double s = from.z() < 0 ? -from.z() / (to.z() - from.z()) : 0;
    detonate(m, from + s * (to - from), pdu::DetonationResult::ground_impact, (now - to).norm(),
             unix_s, own, out, reports);
    return true;
  }
  if (ending) {
    detonate(m, to, pdu::DetonationResult::none, (now - to).norm(), unix_s, own, out, reports);
    return true;
  }

  // its Entity State PDU, by the send rules
  dis::NedState state{.position_ned_m = to,
                      .velocity_ned_mps = m.kinematics.velocity_mps,
                      .acceleration_ned_mps2 = m.kinematics.acceleration_mps2,
                      .attitude = along(m.kinematics.velocity_mps)};
  dyn::SendReason reason{};
  const std::span<const std::byte> pdu =
      m.announcer.update(0, dis::ecef_truth(state, plane_, unix_s), reason);
  if (!pdu.empty()) out.push_back({{pdu.begin(), pdu.end()}, m.id});
  return false;
}

void Battle::detonate(Missile& m, const Eigen::Vector3d& at_ned_m, pdu::DetonationResult result,
                      double miss_m, double unix_s, std::span<const Own> own,
                      std::vector<Outgoing>& out, std::vector<Report>& reports) {
  pdu::Detonation d = stamped(pdu::Detonation{}, unix_s);
  d.firing_entity_id = m.shooter_id;
  d.target_entity_id = m.target.id;
  d.munition_id = m.id;
  d.event_id = m.event;
  d.velocity_ecef_mps = to_wire_f32(plane_.ecef_vector_from_ned(m.kinematics.velocity_mps));
  d.location_ecef_m = to_wire_f64(plane_.ecef_from_ned(at_ned_m));
  d.burst = {.munition = m.spec->entity_type,
             .warhead = kWarheadHighExplosiveBlastFragmentation,
             .fuse = kFuseProximityInfrared,
             .quantity = 1,
             .rate_rpm = 0};
  // relative to the target, in its body axes (its attitude as this node last knew it)
  Eigen::Quaterniond target_attitude = Eigen::Quaterniond::Identity();
  if (m.target.own) target_attitude = own[*m.target.own].attitude;
  const Eigen::Vector3d relative = at_ned_m - m.target_ned_m.value_or(at_ned_m);
  d.location_entity_m = to_wire_f32(target_attitude.conjugate() * relative);
  d.result = result;
  send(d, out);
  reports.push_back({.kind = Report::Kind::detonation,
                     .aircraft = m.shooter,
                     .id = m.shooter_id,
                     .other = m.target.id,
                     .event = m.event,
                     .weapon = config::Weapon::missile,
                     .result = result,
                     .miss_m = miss_m});
  explosions_.push_back({at_ned_m, unix_s, 10});
  // the missile leaves the exercise
  dis::NedState state{.position_ned_m = at_ned_m,
                      .velocity_ned_mps = m.kinematics.velocity_mps,
                      .attitude = along(m.kinematics.velocity_mps)};
  const std::span<const std::byte> last =
      m.announcer.deactivate(0, dis::ecef_truth(state, plane_, unix_s));
  out.push_back({{last.begin(), last.end()}, m.id});
  // this node's own target: the owner (this node) decides now
  if (m.target.own && result == pdu::DetonationResult::entity_proximate_detonation) {
    take_detonation(*m.target.own, d, miss_m, reports);
  }
}

void Battle::check_collisions(double unix_s, double dt_s, std::span<const Own> own,
                              const dis::EntityTable& table, std::vector<Outgoing>& out,
                              std::vector<Report>& reports) {
  // a grid of cubes as wide as anything can close in one frame (and touch): two that could
  // touch during the frame are in neighbouring cubes at its end. Remote entities go in by
  // index, own aircraft after them.
  const std::span<const dis::RemoteEntity> remote = table.entities();
  double fastest_own_mps = 0, widest_m = kDefaultRadiusM;
  for (const Own& o : own) {
    fastest_own_mps = std::max(fastest_own_mps, o.velocity_ned_mps.norm());
    widest_m = std::max(widest_m, o.radius_m);
  }
  // (an own aircraft faster than anything the test looks out for, a wreck the model flung off,
  // would make one cube of the whole sky and every pair a candidate)
  const double cell_m =
      (std::min(fastest_own_mps, kFastestMps) + kFastestMps) * dt_s + 2 * widest_m;
  const auto cell_of = [&](const Eigen::Vector3d& p) {
    const Eigen::Vector3d c = (p / cell_m).array().floor();
    return Eigen::Vector3i(static_cast<int>(c.x()), static_cast<int>(c.y()),
                           static_cast<int>(c.z()));
  };
  const auto key_of = [](const Eigen::Vector3i& c) {
    // 21 bits a coordinate: cubes of a few tens of metres over 10^7 m either way
    const auto bits = [](int v) { return static_cast<std::uint64_t>(v + (1 << 20)) & 0x1FFFFF; };
    return (bits(c.x()) << 42) | (bits(c.y()) << 21) | bits(c.z());
  };
  // only what lies within a cube of the box around the own aircraft goes in the grid
  Eigen::Vector3d low = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity());
  Eigen::Vector3d high = -low;
  for (const Own& o : own) {
    if (!o.flying) continue;
    low = low.cwiseMin(o.position_ned_m);
    high = high.cwiseMax(o.position_ned_m);
  }
  low.array() -= cell_m;
  high.array() += cell_m;
  grid_.clear();
  for (std::size_t k = 0; k < remote.size(); ++k) {
    const Eigen::Vector3d at = plane_.ned_from_ecef(table.track_of(remote[k]).location_ecef_m());
    // a munition touches by its detonation, which its shooter reports
    if (remote[k].entity_type.kind == pdu::kMunitionKind ||
        !((at.array() >= low.array()).all() && (at.array() <= high.array()).all())) {
      continue;
    }
    grid_.emplace_back(key_of(cell_of(at)), static_cast<std::uint32_t>(k));
  }
  for (std::size_t j = 0; j < own.size(); ++j) {
    if (!own[j].flying) continue;
    grid_.emplace_back(key_of(cell_of(own[j].position_ned_m)),
                       static_cast<std::uint32_t>(remote.size() + j));
  }
  std::sort(grid_.begin(), grid_.end());

  for (std::size_t i = 0; i < own.size(); ++i) {
    const Own& self = own[i];
    if (!self.flying) continue;
    const Eigen::Vector3d self_before = aircraft_[i].previous_ned_m.value_or(self.position_ned_m);
    const auto touch = [&](const pdu::EntityId& other, const Eigen::Vector3d& before,
                           const Eigen::Vector3d& now, double radius_m) {
      const dyn::Approach approach =
          dyn::closest_approach(before - self_before, now - self.position_ned_m);
      if (approach.distance_m > self.radius_m + radius_m) return;
      const std::uint64_t key = pdu::entity_key(other);
      for (const auto& [j, k, t] : collided_) {
        if (j == i && k == key) return;
      }
      const Eigen::Vector3d r_start = before - self_before;
      const Eigen::Vector3d r =
          r_start + approach.fraction * ((now - self.position_ned_m) - r_start);
      const Eigen::Vector3d relative_velocity =
          ((now - before) - (self.position_ned_m - self_before)) / dt_s;
      const Eigen::Vector3d contact =
          self.attitude.conjugate() * (r * (self.radius_m / (self.radius_m + radius_m)));
      collide(i, self, other, contact, relative_velocity.norm(), unix_s, out, reports);
    };
    // the 27 neighbouring cubes as 9 runs of the sorted grid: the three cubes above one another
    // have consecutive keys (z is the key's low bits)
    const Eigen::Vector3i centre = cell_of(self.position_ned_m);
    for (int dx = -1; dx <= 1; ++dx) {
      for (int dy = -1; dy <= 1; ++dy) {
        const std::uint64_t first = key_of(centre + Eigen::Vector3i(dx, dy, -1));
        const std::uint64_t last = key_of(centre + Eigen::Vector3i(dx, dy, 1));
        auto it = std::lower_bound(grid_.begin(), grid_.end(), std::pair{first, std::uint32_t{0}});
        for (; it != grid_.end() && it->first <= last; ++it) {
          const std::size_t k = it->second;
          if (k < remote.size()) {
            if (const auto placed = place(table, remote[k], dt_s)) {
              touch(remote[k].id, placed->before_ned_m, placed->now_ned_m, placed->radius_m);
            }
          } else if (const std::size_t j = k - remote.size(); j != i) {
            touch(own[j].id, aircraft_[j].previous_ned_m.value_or(own[j].position_ned_m),
                  own[j].position_ned_m, own[j].radius_m);
          }
        }
      }
    }
  }
}

void Battle::collide(std::size_t i, const Own& self, const pdu::EntityId& other,
                     const Eigen::Vector3d& contact_body_m, double speed_mps, double unix_s,
                     std::vector<Outgoing>& out, std::vector<Report>& reports) {
  collided_.emplace_back(i, pdu::entity_key(other), unix_s);
  ++counters_.collisions;
  pdu::Collision c = stamped(pdu::Collision{}, unix_s);
  c.issuing_entity_id = self.id;
  c.colliding_entity_id = other;
  c.event_id = next_event();
  c.collision_type = pdu::CollisionType::inelastic;
  c.velocity_ecef_mps = to_wire_f32(plane_.ecef_vector_from_ned(self.velocity_ned_mps));
  c.mass_kg = static_cast<float>(self.mass_kg);
  c.location_body_m = to_wire_f32(contact_body_m);
  std::vector<std::byte> bytes(pdu::kCollisionSize);
  pdu::encode_collision(c, bytes);
  out.push_back({std::move(bytes), self.id});
  reports.push_back({.kind = Report::Kind::collision,
                     .aircraft = i,
                     .id = self.id,
                     .other = other,
                     .event = c.event_id,
                     .speed_mps = speed_mps});
  const Damage d = speed_mps >= kCollisionDestroyMps    ? Damage::destroyed
                   : speed_mps >= kCollisionModerateMps ? Damage::moderate
                                                        : Damage::slight;
  damage(i, d, other, c.event_id, 0, reports);
}

void Battle::heard_fire(const pdu::Fire& fire, double unix_s) {
  if (fire.burst.munition.kind != pdu::kMunitionKind || fire.burst.quantity == 0 ||
      fire.burst.munition.category != kGunRoundType.category) {
    return;  // a missile is drawn as the entity it is
  }
  const Eigen::Vector3d velocity = plane_.ned_vector_from_ecef(from_wire(fire.velocity_ecef_mps));
  const double speed = velocity.norm();
  if (speed <= 0 || !(fire.range_m > 0)) return;
  bursts_.push_back({plane_.ned_from_ecef(from_wire(fire.location_ecef_m)), velocity, unix_s,
                     fire.burst.quantity,
                     fire.burst.rate_rpm > 0 ? 60.0 / fire.burst.rate_rpm : 0.0,
                     std::min(static_cast<double>(fire.range_m) / speed, 10.0)});
}

void Battle::heard_detonation(const pdu::Detonation& d, double unix_s, std::span<const Own> own,
                              std::vector<Report>& reports) {
  ++counters_.detonations_received;
  const Eigen::Vector3d at = plane_.ned_from_ecef(from_wire(d.location_ecef_m));
  explosions_.push_back({at, unix_s, missile_of(d.burst.munition) != nullptr ? 10.0 : 3.0});

  // the own aircraft where it was at the detonation's time (its PDU took a moment to come)
  const double age_s =
      std::clamp(pdu::timestamp_reference(d.header.timestamp) == pdu::TimeReference::absolute
                     ? dis::timestamp_age_s(d.header.timestamp, unix_s)
                     : 0.0,
                 0.0, 1.0);
  const auto miss_from = [&](std::size_t i) {
    return (at - (own[i].position_ned_m - own[i].velocity_ned_mps * age_s)).norm();
  };
  if (!(d.target_entity_id == pdu::kNoEntity)) {
    const std::optional<std::size_t> i = own_index(d.target_entity_id, own);
    if (!i) {
      // someone else's target: its owner decides
      if (d.target_entity_id.site == settings_.site &&
          d.target_entity_id.application == settings_.application) {
        ++counters_.detonations_not_ours;
      }
      return;
    }
    take_detonation(*i, d, miss_from(*i), reports);
    return;
  }
  // no target named: every own aircraft within reach
  const config::MissileSpec* spec = missile_of(d.burst.munition);
  const double reach_m = spec != nullptr ? spec->damage_radius_m : kDefaultDamageRadiusM;
  for (std::size_t i = 0; i < own.size(); ++i) {
    if (own[i].present && miss_from(i) <= reach_m) take_detonation(i, d, miss_from(i), reports);
  }
}

void Battle::heard_collision(const pdu::Collision& c, double unix_s, std::span<const Own> own,
                             std::vector<Outgoing>& out, std::vector<Report>& reports) {
  const std::optional<std::size_t> i = own_index(c.colliding_entity_id, own);
  if (!i) return;
  const std::uint64_t key = pdu::entity_key(c.issuing_entity_id);
  for (const auto& [j, k, t] : collided_) {
    if (j == *i && k == key) return;  // seen here already
  }
  const Eigen::Vector3d other_velocity =
      plane_.ned_vector_from_ecef(from_wire(c.velocity_ecef_mps));
  collide(*i, own[*i], c.issuing_entity_id, Eigen::Vector3d::Zero(),
          (other_velocity - own[*i].velocity_ned_mps).norm(), unix_s, out, reports);
}

void Battle::take_detonation(std::size_t i, const pdu::Detonation& d, double miss_m,
                             std::vector<Report>& reports) {
  Damage level = Damage::none;
  const config::MissileSpec* spec = missile_of(d.burst.munition);
  if (spec == nullptr && d.result == pdu::DetonationResult::entity_impact &&
      d.burst.munition.category == kGunRoundType.category) {
    // gun rounds: each one that hit is a step of damage
    const int steps = static_cast<int>(aircraft_[i].damage) + std::max<int>(1, d.burst.quantity);
    level = static_cast<Damage>(std::min(steps, 3));
  } else {
    const double kill = spec != nullptr ? spec->kill_radius_m : kDefaultKillRadiusM;
    const double reach = spec != nullptr ? spec->damage_radius_m : kDefaultDamageRadiusM;
    level = miss_m <= kill                   ? Damage::destroyed
            : miss_m <= 0.5 * (kill + reach) ? Damage::moderate
            : miss_m <= reach                ? Damage::slight
                                             : Damage::none;
  }
  if (level == Damage::none) return;
  ++counters_.hits_taken;
  damage(i, level, d.firing_entity_id, d.event_id, miss_m, reports);
}

void Battle::damage(std::size_t i, Damage level, const pdu::EntityId& by, const pdu::EventId& event,
                    double miss_m, std::vector<Report>& reports) {
  Aircraft& a = aircraft_[i];
  const Damage before = a.damage;
  a.damage = worse(a.damage, level);
  if (a.damage == before) return;
  Report hit{.kind = Report::Kind::hit,
             .aircraft = i,
             .id = a.id,
             .other = by,
             .event = event,
             .damage = a.damage,
             .miss_m = miss_m};
  reports.push_back(hit);
  if (a.damage == Damage::destroyed) {
    ++counters_.destroyed;
    hit.kind = Report::Kind::destroyed;
    reports.push_back(hit);
  }
}

void Battle::deactivate(double unix_s, std::vector<Outgoing>& out) {
  for (Missile& m : missiles_) {
    dis::NedState state{.position_ned_m = m.kinematics.position_m,
                        .velocity_ned_mps = m.kinematics.velocity_mps,
                        .attitude = along(m.kinematics.velocity_mps)};
    const std::span<const std::byte> last =
        m.announcer.deactivate(0, dis::ecef_truth(state, plane_, unix_s));
    out.push_back({{last.begin(), last.end()}, m.id});
  }
  missiles_.clear();
}

void Battle::set_frozen(bool frozen) {
  frozen_ = frozen;
  for (Missile& m : missiles_) m.announcer.set_frozen(frozen);
}

std::optional<Battle::Placed> Battle::place(const dis::EntityTable& remote,
                                            const dis::RemoteEntity& e, double dt_s) const {
  // now where the node draws it; a frame ago by the same dead reckoning
  const dyn::DrTrack& track = remote.track_of(e);
  const double age_s = track.elapsed_s();
  const Eigen::Vector3d step_ecef = dyn::dead_reckon(e.report, age_s).location_ecef_m -
                                    dyn::dead_reckon(e.report, age_s - dt_s).location_ecef_m;
  const Eigen::Vector3d now = plane_.ned_from_ecef(track.location_ecef_m());
  if (!now.allFinite() || !step_ecef.allFinite()) return std::nullopt;
  return Placed{.id = e.id,
                .now_ned_m = now,
                .before_ned_m = now - plane_.ned_vector_from_ecef(step_ecef),
                .attitude = plane_.attitude_from_orientation(track.orientation()),
                .radius_m = radius_of(e.entity_type)};
}

std::optional<std::size_t> Battle::own_index(const pdu::EntityId& id,
                                             std::span<const Own> own) const {
  for (std::size_t i = 0; i < own.size(); ++i) {
    if (own[i].present && own[i].id == id) return i;
  }
  return std::nullopt;
}

const config::MissileSpec* Battle::missile_of(const pdu::EntityType& munition) const {
  for (const config::Specification& s : exercise_.specifications) {
    if (s.weapons.missile && s.weapons.missile->entity_type == munition) {
      return &*s.weapons.missile;
    }
  }
  return nullptr;
}

double Battle::radius_of(const pdu::EntityType& type) const {
  if (type.kind == pdu::kMunitionKind) return kMunitionRadiusM;
  for (const config::Specification& s : exercise_.specifications) {
    if (s.entity_type == type) return 0.5 * s.spec.span_m;
  }
  return kDefaultRadiusM;
}

pdu::EventId Battle::next_event() {
  if (++event_number_ == 0) event_number_ = 1;
  return {settings_.site, settings_.application, event_number_};
}

pdu::EntityId Battle::next_munition_id(std::span<const Own> own) {
  // counting down from the top of the range, past the numbers of this node's aircraft
  for (;;) {
    if (--munition_number_ < pdu::kMinIdNumber) munition_number_ = pdu::kMaxIdNumber;
    const pdu::EntityId id{settings_.site, settings_.application, munition_number_};
    const bool taken =
        own_index(id, own).has_value() || std::any_of(missiles_.begin(), missiles_.end(),
                                                      [&](const Missile& m) { return m.id == id; });
    if (!taken) return id;
  }
}

template <class Pdu>
Pdu Battle::stamped(Pdu pdu, double unix_s) const {
  pdu.header.protocol_version = settings_.protocol_version;
  pdu.header.exercise_id = settings_.exercise_id;
  pdu.header.timestamp = pdu::encode_timestamp(unix_s, pdu::TimeReference::absolute);
  return pdu;
}

void Battle::send(const pdu::Fire& fire, std::vector<Outgoing>& out) {
  std::vector<std::byte> bytes(pdu::kFireSize);
  pdu::encode_fire(fire, bytes);
  out.push_back({std::move(bytes), fire.firing_entity_id});
}

void Battle::send(const pdu::Detonation& detonation, std::vector<Outgoing>& out) {
  std::vector<std::byte> bytes(pdu::encoded_size(detonation));
  pdu::encode_detonation(detonation, bytes);
  out.push_back({std::move(bytes), detonation.firing_entity_id});
  ++counters_.detonations_sent;
}

void Battle::forget(double unix_s) {
  std::erase_if(explosions_, [&](const Explosion& e) {
    return unix_s - e.unix_s > render::kExplosionLifetime_s;
  });
  std::erase_if(bursts_, [&](const Burst& b) {
    return unix_s - b.unix_s > (b.rounds - 1) * b.interval_s + b.flight_time_s;
  });
  std::erase_if(collided_,
                [&](const auto& c) { return unix_s - std::get<2>(c) > kCollisionMemoryS; });
}

}  // namespace disnode::battle
