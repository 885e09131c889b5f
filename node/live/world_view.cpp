#include "node/live/world_view.hpp"

#include <algorithm>
#include <cassert>
#include <limits>
#include <optional>
#include <utility>

#include "dynamics/atmosphere.hpp"
#include "dynamics/intercept.hpp"
#include "dynamics/orientation.hpp"

namespace disnode::node {

namespace {

// an entity in brief, its NED position in float32
EntityPlace place_of(const pdu::EntityId& id, std::uint8_t force_id, bool local,
                     const pdu::EntityType& type, const Eigen::Vector3d& ned_m) {
  return {.id = id,
          .force_id = force_id,
          .local = local,
          .missile = type.kind == pdu::kMunitionKind,
          .north_m = static_cast<float>(ned_m.x()),
          .east_m = static_cast<float>(ned_m.y()),
          .down_m = static_cast<float>(ned_m.z())};
}

}  // namespace

render::Shape shape_of(const pdu::EntityType& type) {
  if (type.kind == pdu::kMunitionKind) return render::Shape::missile;
  if (type.kind != pdu::kPlatformKind || type.domain != pdu::kAirDomain) {
    return render::Shape::generic;
  }
  switch (type.category) {
    case 1:   // fighter
    case 2:   // attack
    case 57:  // trainer
      return render::Shape::small_jet;
    case 3:  // bomber
    case 4:  // cargo, tanker
    case 5:  // ASW, patrol
    case 6:  // electronic warfare
    case 7:  // reconnaissance
    case 8:  // surveillance, C2
    case 87:
    case 88:  // civilian fixed wing, large
    case 89:
      return render::Shape::large_jet;
    case 83:
    case 84:
    case 85:  // civilian fixed wing, small and medium
    case 86:
      return render::Shape::light_propeller;
    default:
      return render::Shape::generic;
  }
}

void show_appearance(std::uint32_t appearance, render::EntitySnapshot& entity) {
  // SISO-REF-010 platform appearance: damage bits 3-4, smoke 5-6, flaming 15
  entity.damage = static_cast<std::uint8_t>((appearance >> 3) & 3);
  entity.smoking = ((appearance >> 5) & 3) != 0;
  entity.flaming = ((appearance >> 15) & 1) != 0;
}

render::HudValues hud_of(const dyn::Snapshot& s) {
  // specific force f = a - g in NED; its component along body -z, over g, is the load factor
  const Eigen::Vector3d specific_force_ned =
      s.acceleration_ned_mps2 - Eigen::Vector3d(0, 0, dyn::kGravityMps2);
  const Eigen::Vector3d body_z_ned = dyn::dcm_from_quaternion(s.attitude).col(2);
  return {.heading_rad = s.euler.psi_rad,
          .pitch_rad = s.euler.theta_rad,
          .roll_rad = s.euler.phi_rad,
          .airspeed_mps = s.airspeed_mps,
          .altitude_m = -s.position_ned_m.z(),
          .load_factor_g = -specific_force_ned.dot(body_z_ned) / dyn::kGravityMps2};
}

WorldView::WorldView(render::View view, double trail_s, double trail_step_s)
    : trail_s_(trail_s), trail_step_s_(trail_step_s) {
  world_.camera.view = view;
}

const render::WorldSnapshot& WorldView::update(double time_s, const LocalFlight& flight,
                                               const dis::EntityTable* remote,
                                               const dyn::TangentPlane& plane,
                                               const battle::Battle* battle, double unix_s) {
  begin(time_s, flight.fleet().size() + (remote != nullptr ? remote->size() : 0));
  for (std::size_t i = 0; i < flight.fleet().size(); ++i) add_local(i, flight, battle, time_s);
  if (remote != nullptr) {
    for (const dis::RemoteEntity& e : remote->entities()) {
      const dyn::DrTrack& track = remote->track_of(e);
      add_remote(e, track, plane.ned_from_ecef(track.location_ecef_m()), plane, time_s);
    }
  }
  if (battle != nullptr) show(*battle, unix_s, time_s);
  return world_;
}

void WorldView::begin(double time_s, std::size_t entities) {
  world_.time_s = time_s;
  world_.entities.clear();
  world_.explosions.clear();
  world_.tracers.clear();
  world_.camera.piloted_id.reset();
  // (after take(), the storage of the snapshot it swapped in)
  world_.entities.reserve(entities);
  sample_trails_ = trail_s_ > 0 && time_s - last_trail_time_s_ >= trail_step_s_;
  if (sample_trails_) {
    last_trail_time_s_ = time_s;
    // trails of entities gone for a whole trail length go too
    std::erase_if(trails_,
                  [&](const auto& kv) { return time_s - kv.second.last_seen_s > trail_s_; });
  }
}

bool WorldView::add_local(std::size_t i, const LocalFlight& flight, const battle::Battle* battle,
                          double time_s) {
  // local aircraft at truth; local ids are below 2^16, remote ones carry site and application
  const dyn::Fleet& fleet = flight.fleet();
  if (fleet.held(i)) return false;  // not in the exercise
  const dyn::Snapshot s = fleet.snapshot(i);
  const config::AircraftSetup& setup = flight.setup(i);
  const auto id = static_cast<std::uint64_t>(setup.initial.id);
  const bool camera =
      !world_.camera.piloted_id && setup.initial.status == dyn::FlightStatus::piloted;
  if (camera) {
    world_.camera.piloted_id = id;
    world_.hud = hud_of(s);
  }
  render::EntitySnapshot entity{.label = setup.marking,
                                .shape = shape_of(setup.entity_type),
                                .force_id = setup.force_id,
                                .position_ned_m = s.position_ned_m,
                                .attitude_body_to_ned = dyn::eigen_quaternion(s.attitude),
                                .trail_ned_m = {}};
  if (battle != nullptr) {
    show_appearance(battle::appearance_bits(battle->damage(i)), entity);
    if (camera) {
      world_.hud.gun_rounds = battle->rounds_left(i);
      world_.hud.missiles = battle->missiles_left(i);
      world_.hud.damage = static_cast<std::uint8_t>(battle->damage(i));
    }
  }
  add(id, std::move(entity), time_s);
  return true;
}

void WorldView::add_remote(const dis::RemoteEntity& e, const dyn::DrTrack& track,
                           const Eigen::Vector3d& position_ned_m, const dyn::TangentPlane& plane,
                           double time_s) {
  render::EntitySnapshot entity{
      .label = std::string(e.marking.text()),
      .shape = shape_of(e.entity_type),
      .force_id = e.force_id,
      .position_ned_m = position_ned_m,
      .attitude_body_to_ned = plane.attitude_from_orientation(track.orientation()),
      .trail_ned_m = {}};
  show_appearance(e.appearance, entity);
  add(pdu::entity_key(e.id), std::move(entity), time_s);
}

void WorldView::show(const battle::Battle& battle, double unix_s, double time_s) {
  // this node's missiles, after the aircraft
  for (const battle::MissileView& m : battle.missiles()) {
    add(pdu::entity_key(m.id),
        {.label = std::string(battle::kMissileMarking),
         .shape = render::Shape::missile,
         .force_id = m.force_id,
         .position_ned_m = m.position_ned_m,
         .attitude_body_to_ned = m.attitude,
         .trail_ned_m = {}},
        time_s);
  }
  for (const battle::Explosion& e : battle.explosions()) {
    const double age_s = unix_s - e.unix_s;
    if (age_s < 0 || age_s > render::kExplosionLifetime_s) continue;
    world_.explosions.push_back(
        {.position_ned_m = e.position_ned_m, .age_s = age_s, .radius_m = e.radius_m});
  }
  // each round in flight, a streak of its last few hundredths of a second
  constexpr double kStreakS = 0.03;
  const Eigen::Vector3d gravity(0, 0, dyn::kGravityMps2);
  for (const battle::Burst& b : battle.bursts()) {
    for (int k = 0; k < b.rounds; ++k) {
      const double t_s = unix_s - (b.unix_s + k * b.interval_s);
      if (t_s < 0 || t_s > b.flight_time_s) continue;
      world_.tracers.push_back(
          {.head_ned_m = dyn::ballistic_position(b.muzzle_ned_m, b.velocity_ned_mps, gravity, t_s),
           .tail_ned_m = dyn::ballistic_position(b.muzzle_ned_m, b.velocity_ned_mps, gravity,
                                                 std::max(0.0, t_s - kStreakS))});
    }
  }
}

void WorldView::take(double time_s, double unix_s, const LocalFlight& flight,
                     const dis::Announcer& announcer, const dis::EntityTable& remote,
                     const dyn::TangentPlane& plane, const battle::Battle& battle,
                     const SeatDetail& detail, SeatSnapshot& w) {
  // one pass over the table, which at 100,000 entities is tens of megabytes: every entity's
  // place, and update()'s entity and the facts of those asked for in full
  const dyn::Fleet& fleet = flight.fleet();
  begin(time_s, fleet.size() + battle.missiles().size());
  w.unix_s = unix_s;
  w.facts.clear();
  w.places.clear();
  w.places.reserve(fleet.size() + remote.size() + battle.missiles().size());
  std::optional<Eigen::Vector3d> centre_ned_m;  // the first aircraft's
  for (std::size_t i = 0; i < fleet.size(); ++i) {
    if (!add_local(i, flight, &battle, time_s)) continue;
    const render::EntitySnapshot& entity = world_.entities.back();
    if (!centre_ned_m) centre_ned_m = entity.position_ned_m;
    const pdu::EntityState& pdu = announcer.pdu(i);
    w.places.push_back(
        place_of(pdu.entity_id, pdu.force_id, true, pdu.entity_type, entity.position_ned_m));
    const bool piloted = flight.setup(i).initial.status == dyn::FlightStatus::piloted;
    EntityFacts& f =
        w.facts.emplace_back(EntityFacts{.id = pdu.entity_id,
                                         .marking = pdu.marking,
                                         .entity_type = pdu.entity_type,
                                         .dr_algorithm = pdu.dead_reckoning.algorithm,
                                         .local = true,
                                         .piloted = piloted,
                                         .aircraft = i,
                                         .speed_mps = fleet.snapshot(i).velocity_body_mps.norm(),
                                         .pdus = announcer.sent(i),
                                         .last_heard_unix_s = unix_s,
                                         .controls = std::nullopt,
                                         .trim = std::nullopt,
                                         .live = false});
    if (piloted) {
      f.controls = fleet.controls(i);
      f.trim = flight.trim_controls(i);
    }
  }

  // remote entities: in full those near the first aircraft (all when there is none) or asked for
  const double radius2_m2 =
      centre_ned_m ? detail.radius_m * detail.radius_m : std::numeric_limits<double>::infinity();
  const Eigen::Vector3d centre = centre_ned_m.value_or(Eigen::Vector3d::Zero());
  const auto in_full = [&](const Eigen::Vector3d& ned_m, const pdu::EntityId& id) {
    return (ned_m - centre).squaredNorm() <= radius2_m2 ||
           std::find(detail.ids.begin(), detail.ids.end(), pdu::entity_key(id)) != detail.ids.end();
  };
  for (const dis::RemoteEntity& r : remote.entities()) {
    const dyn::DrTrack& track = remote.track_of(r);
    const Eigen::Vector3d ned_m = plane.ned_from_ecef(track.location_ecef_m());
    w.places.push_back(place_of(r.id, r.force_id, false, r.entity_type, ned_m));
    if (!in_full(ned_m, r.id)) continue;
    add_remote(r, track, ned_m, plane, time_s);
    w.facts.push_back({.id = r.id,
                       .marking = r.marking,
                       .entity_type = r.entity_type,
                       .dr_algorithm = static_cast<std::uint8_t>(r.report.algorithm),
                       .local = false,
                       .piloted = false,
                       .aircraft = std::nullopt,
                       .speed_mps = r.report.velocity_dr_axes_mps.norm(),
                       .pdus = r.pdus,
                       .last_heard_unix_s = remote.last_heard_unix_s(r),
                       .controls = std::nullopt,
                       .trim = std::nullopt,
                       .live = false});
  }

  // the node's missiles
  show(battle, unix_s, time_s);
  pdu::Marking missile_marking;
  missile_marking.assign(battle::kMissileMarking);
  for (const battle::MissileView& m : battle.missiles()) {
    w.places.push_back(place_of(m.id, m.force_id, true, m.entity_type, m.position_ned_m));
    w.facts.push_back({.id = m.id,
                       .marking = missile_marking,
                       .entity_type = m.entity_type,
                       .dr_algorithm = static_cast<std::uint8_t>(dyn::DrAlgorithm::fpw),
                       .local = true,
                       .piloted = false,
                       .aircraft = std::nullopt,
                       .speed_mps = m.speed_mps,
                       .pdus = m.pdus,
                       .last_heard_unix_s = unix_s,
                       .controls = std::nullopt,
                       .trim = std::nullopt,
                       .live = false});
  }
  assert(w.facts.size() == world_.entities.size());
  w.whole = w.facts.size() == w.places.size();

  // swapped in rather than copied: this view keeps w's old storage for its next snapshot
  std::swap(w.scene, world_);
  world_.camera = w.scene.camera;  // the view chosen at the start stays for the next ones
}

void WorldView::add(std::uint64_t id, render::EntitySnapshot entity, double time_s) {
  render::EntitySnapshot& e = world_.entities.emplace_back(std::move(entity));
  e.id = id;
  if (trail_s_ <= 0) return;
  Trail& t = trails_[id];
  t.last_seen_s = time_s;
  std::deque<Eigen::Vector3d>& trail = t.positions_ned_m;
  if (sample_trails_) {
    trail.push_back(e.position_ned_m);
    const auto keep = static_cast<std::size_t>(trail_s_ / trail_step_s_) + 1;
    while (trail.size() > keep) trail.pop_front();
  }
  e.trail_ned_m.assign(trail.begin(), trail.end());
  e.trail_ned_m.push_back(e.position_ned_m);
}

}  // namespace disnode::node
