#include "node/battle/battle.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <vector>

#include "config/exercise.hpp"
#include "dis/dis_mapping.hpp"
#include "pdu/pdu.hpp"

namespace disnode::battle {
namespace {

constexpr double kBattleUnixS = 1.7e9;
constexpr double kA4RadiusM = 0.5 * 27.5 * 0.3048;  // half its span
const pdu::EntityId kOwnId{1, 1, 1};
const pdu::EntityId kRemoteId{2, 1, 7};
constexpr pdu::EntityType kA4Type{
    .kind = 1, .domain = 2, .country = 225, .category = 2, .subcategory = 1};

config::Exercise a4_exercise() {
  return config::load_exercise(std::filesystem::path(DISNODE_SOURCE_DIR) /
                               "config/aircraft/a4.dat");
}

// Another node's aircraft in a dead-reckoned table: its Entity State PDUs as that node would
// send them (through an Announcer), of a straight flight at constant velocity.
class RemoteAircraft {
 public:
  RemoteAircraft(const dyn::TangentPlane& plane, double frame_step_s, std::uint8_t force_id = 2)
      : plane_(plane),
        announcer_(std::array{dis::LocalEntity{.entity_id = kRemoteId,
                                               .entity_type = kA4Type,
                                               .force_id = force_id,
                                               .marking = "BANDIT",
                                               .algorithm = dyn::DrAlgorithm::fpw}},
                   {}),
        table_({.entity_limit = 10, .frame_step_s = frame_step_s, .timeout_s = 100}) {}

  // reported flying from `position_ned_m` at `velocity_ned_mps`, at unix_s
  void report(const Eigen::Vector3d& position_ned_m, const Eigen::Vector3d& velocity_ned_mps,
              double unix_s) {
    const dis::NedState state{
        .position_ned_m = position_ned_m,
        .velocity_ned_mps = velocity_ned_mps,
        .attitude = Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitX(), velocity_ned_mps)};
    const auto bytes = announcer_.set_appearance(0, 0, 0, dis::ecef_truth(state, plane_, unix_s));
    pdu::EntityState pdu;
    ASSERT_EQ(pdu::decode_entity_state(bytes, pdu).status, pdu::DecodeStatus::ok);
    table_.apply(pdu, unix_s, [](const dis::RemoteEntity&) {});
  }
  void advance(double unix_s) {
    table_.advance(unix_s, [](const dis::RemoteEntity&) {});
  }
  const dis::EntityTable& table() const { return table_; }

 private:
  dyn::TangentPlane plane_;
  dis::Announcer announcer_;
  dis::EntityTable table_;
};

Own own_a4(const Eigen::Vector3d& position_ned_m, const Eigen::Vector3d& velocity_ned_mps) {
  return {
      .id = kOwnId,
      .force_id = 1,
      .position_ned_m = position_ned_m,
      .velocity_ned_mps = velocity_ned_mps,
      .attitude = Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitX(), velocity_ned_mps),
      .radius_m = kA4RadiusM,
      .mass_kg = 8000};
}

std::vector<Report> of_kind(const std::vector<Report>& reports, Report::Kind kind) {
  std::vector<Report> found;
  for (const Report& r : reports) {
    if (r.kind == kind) found.push_back(r);
  }
  return found;
}

// the PDUs of `out` of one type, decoded
template <class Pdu>
std::vector<Pdu> decoded(const std::vector<Outgoing>& out) {
  std::vector<Pdu> found;
  for (const Outgoing& o : out) {
    pdu::Pdu any;
    if (pdu::decode_pdu(o.bytes, any).status != pdu::DecodeStatus::ok) continue;
    if (const Pdu* p = std::get_if<Pdu>(&any)) found.push_back(*p);
  }
  return found;
}

// Two aircraft flown head-on at 200 m/s closing speed, 3 m apart sideways, at 10 Hz and 60 Hz:
// at 10 Hz no frame finds them within the sum of their radii (20 m closed per frame), but the
// closest approach between frames does, once.
TEST(Battle, AHeadOnPassIsCaughtBetweenFramesAtTenAndSixtyHertz) {
  const config::Exercise exercise = a4_exercise();
  for (const double rate_hz : {10.0, 60.0}) {
    SCOPED_TRACE(rate_hz);
    const double dt = 1 / rate_hz;
    const dyn::TangentPlane plane(dyn::geodetic_from_deg(36.6, -121.9, 0));
    Battle battle(exercise, exercise.aircraft, plane, {});
    RemoteAircraft remote(plane, dt);
    const Eigen::Vector3d own_velocity(100, 0, 0), remote_velocity(-100, 0, 0);
    // they meet at t = 5 s, half-way between two frames at 10 Hz
    const Eigen::Vector3d remote_start(1010 + 10, 3, -500);
    remote.report(remote_start, remote_velocity, kBattleUnixS);
    std::vector<Outgoing> out;
    std::vector<Report> reports;
    double nearest_frame_m = 1e9;
    const double radii_m = 2 * kA4RadiusM;
    for (int k = 0; k <= static_cast<int>(8 * rate_hz); ++k) {
      const double t = k * dt;
      if (k > 0) remote.advance(kBattleUnixS + t);
      const Own self = own_a4(Eigen::Vector3d(10 + 100 * t, 0, -500), own_velocity);
      const Eigen::Vector3d there = remote_start + remote_velocity * t;
      nearest_frame_m = std::min(nearest_frame_m, (there - self.position_ned_m).norm());
      battle.frame(kBattleUnixS + t, dt, std::span(&self, 1), remote.table(), out, reports);
    }
    if (rate_hz == 10) {
      EXPECT_GT(nearest_frame_m, radii_m);  // no frame alone sees it
    }
    const auto collisions = of_kind(reports, Report::Kind::collision);
    ASSERT_EQ(collisions.size(), 1u);
    EXPECT_EQ(collisions[0].other, kRemoteId);
    EXPECT_NEAR(collisions[0].speed_mps, 200, 1);
    EXPECT_EQ(battle.damage(0), Damage::destroyed);  // from 50 m/s
    ASSERT_EQ(decoded<pdu::Collision>(out).size(), 1u);
    const pdu::Collision c = decoded<pdu::Collision>(out)[0];
    EXPECT_EQ(c.issuing_entity_id, kOwnId);
    EXPECT_EQ(c.colliding_entity_id, kRemoteId);
    EXPECT_NEAR(c.mass_kg, 8000, 1e-3);
    // the contact point is ahead of the aircraft and to its right, within its sphere
    EXPECT_GT(c.location_body_m[0], -1);
    EXPECT_LE(std::hypot(c.location_body_m[0], c.location_body_m[1], c.location_body_m[2]),
              kA4RadiusM + 1e-3);
  }
}

TEST(Battle, APassWiderThanBothSpheresIsNoCollision) {
  const config::Exercise exercise = a4_exercise();
  const dyn::TangentPlane plane(dyn::geodetic_from_deg(36.6, -121.9, 0));
  Battle battle(exercise, exercise.aircraft, plane, {});
  const double dt = 0.1;
  RemoteAircraft remote(plane, dt);
  const Eigen::Vector3d remote_start(1020, 9, -500);  // 9 m abeam: the spheres are 8.4 m
  remote.report(remote_start, {-100, 0, 0}, kBattleUnixS);
  std::vector<Outgoing> out;
  std::vector<Report> reports;
  for (int k = 0; k <= 80; ++k) {
    if (k > 0) remote.advance(kBattleUnixS + k * dt);
    const Own self = own_a4(Eigen::Vector3d(10 + 10.0 * k, 0, -500), {100, 0, 0});
    battle.frame(kBattleUnixS + k * dt, dt, std::span(&self, 1), remote.table(), out, reports);
  }
  EXPECT_TRUE(of_kind(reports, Report::Kind::collision).empty());
  EXPECT_EQ(battle.damage(0), Damage::none);
}

// A missile fired at a crossing target 2 km ahead: locked, flown by proportional navigation,
// detonated at its closest approach within the fuze distance; its PDUs say so. The miss
// distance is checked against the target's own straight path (a second computation).
TEST(Battle, AMissileFlownAtACrossingTargetDetonatesWithinItsFuze) {
  const config::Exercise exercise = a4_exercise();
  const config::MissileSpec& spec = *exercise.specifications[0].weapons.missile;
  const dyn::TangentPlane plane(dyn::geodetic_from_deg(36.6, -121.9, 0));
  Battle battle(exercise, exercise.aircraft, plane, BattleSettings{});
  const double dt = 1.0 / 60;
  RemoteAircraft remote(plane, dt);
  const Eigen::Vector3d target_start(2000, -300, -1000), target_velocity(0, 150, 0);
  remote.report(target_start, target_velocity, kBattleUnixS);
  const Own shooter = own_a4({0, 0, -1000}, {200, 0, 0});
  battle.fire(0, config::Weapon::missile);

  std::vector<Outgoing> out;
  std::vector<Report> reports;
  double detonated_s = -1;
  for (int k = 0; k < 60 * 12 && detonated_s < 0; ++k) {
    const double t = k * dt;
    if (k > 0) remote.advance(kBattleUnixS + t);
    Own self = shooter;
    self.position_ned_m += shooter.velocity_ned_mps * t;
    battle.frame(kBattleUnixS + t, dt, std::span(&self, 1), remote.table(), out, reports);
    if (!of_kind(reports, Report::Kind::detonation).empty()) detonated_s = t;
  }
  const auto fired = of_kind(reports, Report::Kind::fired);
  ASSERT_EQ(fired.size(), 1u);
  EXPECT_EQ(fired[0].other, kRemoteId);
  EXPECT_EQ(battle.missiles_left(0), spec.count - 1);
  const auto detonations = of_kind(reports, Report::Kind::detonation);
  ASSERT_EQ(detonations.size(), 1u);
  EXPECT_EQ(detonations[0].result, pdu::DetonationResult::entity_proximate_detonation);
  EXPECT_LE(detonations[0].miss_m, spec.fuze_m);
  EXPECT_EQ(detonations[0].event, fired[0].event);
  // a 2 km chase at 580 m/s against a 150 m/s crosser: a few seconds
  EXPECT_GT(detonated_s, 2);
  EXPECT_LT(detonated_s, 6);

  // on the wire: one Fire, the missile's Entity State PDUs (a munition, kind 2), one Detonation
  // and the missile's deactivation
  const auto fires = decoded<pdu::Fire>(out);
  ASSERT_EQ(fires.size(), 1u);
  EXPECT_EQ(fires[0].firing_entity_id, kOwnId);
  EXPECT_EQ(fires[0].target_entity_id, kRemoteId);
  EXPECT_EQ(fires[0].burst.munition, spec.entity_type);
  EXPECT_EQ(fires[0].burst.warhead, kWarheadHighExplosiveBlastFragmentation);
  EXPECT_EQ(fires[0].burst.fuse, kFuseProximityInfrared);
  const auto detonation_pdus = decoded<pdu::Detonation>(out);
  ASSERT_EQ(detonation_pdus.size(), 1u);
  const pdu::Detonation& d = detonation_pdus[0];
  EXPECT_EQ(d.event_id, fires[0].event_id);
  EXPECT_EQ(d.munition_id, fires[0].munition_id);
  EXPECT_EQ(d.result, pdu::DetonationResult::entity_proximate_detonation);
  const Eigen::Vector3d at = plane.ned_from_ecef(dis::from_wire(d.location_ecef_m));
  const Eigen::Vector3d target_then = target_start + target_velocity * detonated_s;
  EXPECT_LT((at - target_then).norm(), spec.fuze_m + 150 * dt);
  int missile_states = 0;
  bool deactivated = false;
  for (const pdu::EntityState& s : decoded<pdu::EntityState>(out)) {
    EXPECT_EQ(s.entity_id, fires[0].munition_id);
    EXPECT_EQ(s.entity_type.kind, pdu::kMunitionKind);
    ++missile_states;
    deactivated = (s.appearance & dis::kAppearanceDeactivated) != 0;
  }
  EXPECT_GE(missile_states, 2);
  EXPECT_TRUE(deactivated);  // its last word
  EXPECT_TRUE(battle.missiles().empty());
}

TEST(Battle, NoMissileIsFiredWithoutALock) {
  const config::Exercise exercise = a4_exercise();
  const dyn::TangentPlane plane(dyn::geodetic_from_deg(36.6, -121.9, 0));
  const double dt = 1.0 / 60;
  for (const auto& [where, force] :
       {std::pair{Eigen::Vector3d(-2000, 0, -1000), 2},    // behind
        std::pair{Eigen::Vector3d(2000, 2000, -1000), 2},  // 45 degrees off the nose
        std::pair{Eigen::Vector3d(9000, 0, -1000), 2},     // beyond the seeker's range
        std::pair{Eigen::Vector3d(2000, 0, -1000), 1}}) {  // its own force
    Battle battle(exercise, exercise.aircraft, plane, {});
    RemoteAircraft remote(plane, dt, static_cast<std::uint8_t>(force));
    remote.report(where, {0, 150, 0}, kBattleUnixS);
    const Own self = own_a4({0, 0, -1000}, {200, 0, 0});
    battle.fire(0, config::Weapon::missile);
    std::vector<Outgoing> out;
    std::vector<Report> reports;
    battle.frame(kBattleUnixS, dt, std::span(&self, 1), remote.table(), out, reports);
    EXPECT_EQ(of_kind(reports, Report::Kind::no_lock).size(), 1u);
    EXPECT_TRUE(out.empty());
    EXPECT_EQ(battle.missiles_left(0), 2);
  }
}

// The owner decides: a detonation naming one of its aircraft damages it by miss distance; one
// naming an entity it does not own changes nothing.
TEST(Battle, ADetonationDamagesOnlyTheAircraftItNamesByMissDistance) {
  const config::Exercise exercise = a4_exercise();
  const config::MissileSpec& spec = *exercise.specifications[0].weapons.missile;
  const dyn::TangentPlane plane(dyn::geodetic_from_deg(36.6, -121.9, 0));
  const Own self = own_a4({0, 0, -1000}, {200, 0, 0});
  const auto detonation_at = [&](double miss_m, pdu::EntityId target, pdu::EntityType munition) {
    pdu::Detonation d;
    d.firing_entity_id = kRemoteId;
    d.target_entity_id = target;
    d.event_id = {2, 1, 9};
    d.burst.munition = munition;
    d.burst.quantity = 1;
    const Eigen::Vector3d at = self.position_ned_m + Eigen::Vector3d(0, miss_m, 0);
    const Eigen::Vector3d ecef = plane.ecef_from_ned(at);
    d.location_ecef_m = dis::to_wire_f64(ecef);
    d.result = pdu::DetonationResult::entity_proximate_detonation;
    return d;
  };
  struct Case {
    double miss_m;
    pdu::EntityId target;
    pdu::EntityType munition;
    Damage expected;
  };
  const double kill = spec.kill_radius_m, reach = spec.damage_radius_m;
  for (const Case& c :
       {Case{0.5 * kill, kOwnId, spec.entity_type, Damage::destroyed},
        Case{0.5 * (kill + reach) - 0.1, kOwnId, spec.entity_type, Damage::moderate},
        Case{reach - 0.1, kOwnId, spec.entity_type, Damage::slight},
        Case{reach + 0.1, kOwnId, spec.entity_type, Damage::none},
        // another tool's munition: the default radii
        Case{kDefaultKillRadiusM - 0.1, kOwnId, {.kind = 2}, Damage::destroyed},
        Case{kDefaultDamageRadiusM + 0.1, kOwnId, {.kind = 2}, Damage::none},
        // naming an entity this node does not own, even right beside its own
        Case{0.1, {1, 1, 2}, spec.entity_type, Damage::none},
        Case{0.1, {3, 3, 3}, spec.entity_type, Damage::none}}) {
    SCOPED_TRACE(c.miss_m);
    Battle battle(exercise, exercise.aircraft, plane, BattleSettings{});
    std::vector<Report> reports;
    battle.heard_detonation(detonation_at(c.miss_m, c.target, c.munition), kBattleUnixS,
                            std::span(&self, 1), reports);
    EXPECT_EQ(battle.damage(0), c.expected);
    EXPECT_EQ(of_kind(reports, Report::Kind::hit).size(), c.expected == Damage::none ? 0u : 1u);
    EXPECT_EQ(of_kind(reports, Report::Kind::destroyed).size(),
              c.expected == Damage::destroyed ? 1u : 0u);
    EXPECT_EQ(battle.counters().detonations_not_ours,
              (c.target == pdu::EntityId{1, 1, 2}) ? 1u : 0u);
  }
}

TEST(Battle, GunRoundsThatHitAddADamageStepEach) {
  const config::Exercise exercise = a4_exercise();
  const dyn::TangentPlane plane(dyn::geodetic_from_deg(36.6, -121.9, 0));
  const Own self = own_a4({0, 0, -1000}, {200, 0, 0});
  Battle battle(exercise, exercise.aircraft, plane, {});
  std::vector<Report> reports;
  for (const auto& [rounds, expected] :
       {std::pair{1, Damage::slight}, std::pair{1, Damage::moderate},
        std::pair{4, Damage::destroyed}}) {
    pdu::Detonation d;
    d.firing_entity_id = kRemoteId;
    d.target_entity_id = kOwnId;
    d.burst = {.munition = kGunRoundType, .quantity = static_cast<std::uint16_t>(rounds)};
    const Eigen::Vector3d ecef = plane.ecef_from_ned(self.position_ned_m);
    d.location_ecef_m = dis::to_wire_f64(ecef);
    d.result = pdu::DetonationResult::entity_impact;
    battle.heard_detonation(d, kBattleUnixS, std::span(&self, 1), reports);
    EXPECT_EQ(battle.damage(0), expected);
  }
}

// An aircraft out of the exercise (held or removed) takes nothing; restored for its return,
// it is as new: undamaged, its guns and missiles full again.
TEST(Battle, AnAircraftOutOfTheExerciseIsUntouchedAndRestoredAsNew) {
  const config::Exercise exercise = a4_exercise();
  const config::Weapons& weapons = exercise.specifications[0].weapons;
  const dyn::TangentPlane plane(dyn::geodetic_from_deg(36.6, -121.9, 0));
  Own self = own_a4({0, 0, -1000}, {200, 0, 0});
  Battle battle(exercise, exercise.aircraft, plane, {});
  pdu::Detonation d;
  d.firing_entity_id = kRemoteId;
  d.target_entity_id = kOwnId;
  d.burst = {.munition = kGunRoundType, .quantity = 4};
  d.location_ecef_m = dis::to_wire_f64(plane.ecef_from_ned(self.position_ned_m));
  d.result = pdu::DetonationResult::entity_impact;
  std::vector<Report> reports;

  self.present = self.flying = false;
  battle.heard_detonation(d, kBattleUnixS, std::span(&self, 1), reports);
  d.target_entity_id = pdu::kNoEntity;  // by reach: it is not there either
  battle.heard_detonation(d, kBattleUnixS, std::span(&self, 1), reports);
  EXPECT_EQ(battle.damage(0), Damage::none);
  EXPECT_TRUE(reports.empty());

  // back in: it fires a burst, then is destroyed, and fires nothing more
  self.present = self.flying = true;
  RemoteAircraft bandit(plane, 1.0 / 60);
  bandit.report({600, 0, -1000}, {-200, 0, 0}, kBattleUnixS);
  std::vector<Outgoing> out;
  battle.fire(0, config::Weapon::gun);
  battle.frame(kBattleUnixS, 1.0 / 60, std::span(&self, 1), bandit.table(), out, reports);
  ASSERT_EQ(battle.rounds_left(0), weapons.gun->rounds - config::kRoundsPerBurst);
  d.target_entity_id = kOwnId;
  battle.heard_detonation(d, kBattleUnixS, std::span(&self, 1), reports);
  ASSERT_EQ(battle.damage(0), Damage::destroyed);
  out.clear();
  battle.fire(0, config::Weapon::missile);
  battle.frame(kBattleUnixS, 1.0 / 60, std::span(&self, 1), bandit.table(), out, reports);
  EXPECT_TRUE(decoded<pdu::Fire>(out).empty());

  battle.restore(0);
  EXPECT_EQ(battle.damage(0), Damage::none);
  EXPECT_EQ(battle.rounds_left(0), weapons.gun->rounds);
  EXPECT_EQ(battle.missiles_left(0), weapons.missile->count);
}

// A burst fired from 400 m dead astern of a target flying straight on: rounds along their
// ballistic paths (they drop 0.8 m over 0.4 s) hit it, and one Detonation says how many, when
// the first arrives; fired wide, none hit and the burst ends with a dud detonation.
TEST(Battle, AGunBurstFromAsternHitsAndOneFiredWideMisses) {
  const config::Exercise exercise = a4_exercise();
  const config::GunSpec& gun = *exercise.specifications[0].weapons.gun;
  const dyn::TangentPlane plane(dyn::geodetic_from_deg(36.6, -121.9, 0));
  for (const double offset_m : {0.0, 60.0}) {
    SCOPED_TRACE(offset_m);
    Battle battle(exercise, exercise.aircraft, plane, {});
    const double dt = 1.0 / 60;
    RemoteAircraft remote(plane, dt);
    remote.report({400, offset_m, -1000}, {200, 0, 0}, kBattleUnixS);
    battle.fire(0, config::Weapon::gun);
    std::vector<Outgoing> out;
    std::vector<Report> reports;
    for (int k = 0; k < 120; ++k) {
      const double t = k * dt;
      if (k > 0) remote.advance(kBattleUnixS + t);
      const Own self = own_a4(Eigen::Vector3d(200 * t, 0, -1000), {200, 0, 0});
      battle.frame(kBattleUnixS + t, dt, std::span(&self, 1), remote.table(), out, reports);
    }
    EXPECT_EQ(battle.rounds_left(0), gun.rounds - config::kRoundsPerBurst);
    const auto fires = decoded<pdu::Fire>(out);
    ASSERT_EQ(fires.size(), 1u);
    EXPECT_EQ(fires[0].burst.quantity, config::kRoundsPerBurst);
    EXPECT_EQ(fires[0].burst.munition, kGunRoundType);
    const auto detonations = decoded<pdu::Detonation>(out);
    ASSERT_EQ(detonations.size(), 1u);
    EXPECT_EQ(detonations[0].event_id, fires[0].event_id);
    if (offset_m == 0) {
      EXPECT_EQ(detonations[0].result, pdu::DetonationResult::entity_impact);
      EXPECT_EQ(detonations[0].target_entity_id, kRemoteId);
      EXPECT_GE(detonations[0].burst.quantity, 10);  // most of the burst, the rest drop below
    } else {
      EXPECT_EQ(detonations[0].result, pdu::DetonationResult::none);
      EXPECT_EQ(detonations[0].target_entity_id, pdu::kNoEntity);
    }
  }
}

}  // namespace
}  // namespace disnode::battle
