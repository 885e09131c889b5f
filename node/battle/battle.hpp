#pragma once
// What happens between the aircraft of an exercise beyond flying: this node's shots (a gun
// burst, a missile it flies to its target by proportional navigation), the detonations and
// collisions that touch its own aircraft, and the damage they do by the DIS rule (the node that
// owns an aircraft decides what befell it). No sockets and no logging: the node sends the PDUs
// and logs the reports this hands back. docs/battlefield.md has every rule and number.
//
// Frames: the node's NED tangent plane inside, ECEF on the wire.

#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <tuple>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "config/exercise.hpp"
#include "dis/announcer.hpp"
#include "dis/entity_table.hpp"
#include "dynamics/geodesy.hpp"
#include "dynamics/intercept.hpp"
#include "pdu/collision.hpp"
#include "pdu/warfare.hpp"

namespace disnode::battle {

// SISO-REF-010 warheads and fuses of the munitions this node fires.
inline constexpr std::uint16_t kWarheadHighExplosiveIncendiary = 1200;          // a 20 mm round
inline constexpr std::uint16_t kWarheadHighExplosiveBlastFragmentation = 1620;  // a missile
inline constexpr std::uint16_t kFuseContact = 1000;
inline constexpr std::uint16_t kFuseProximityInfrared = 3700;
// A gun round's entity type: munition (2), anti-air (1), USA (225), ballistic (2).
inline constexpr pdu::EntityType kGunRoundType{
    .kind = pdu::kMunitionKind, .domain = 1, .country = 225, .category = 2};

// What a received detonation does by miss distance when the munition is none this exercise's
// aircraft carry (another tool's): destroyed within 5 m, damaged within 15 m.
inline constexpr double kDefaultKillRadiusM = 5, kDefaultDamageRadiusM = 15;
// A collision by relative speed: destroyed from 50 m/s, moderate from 15 m/s, slight below.
inline constexpr double kCollisionDestroyMps = 50, kCollisionModerateMps = 15;
// A pair that collided is not counted again for this long (they touch over several frames).
inline constexpr double kCollisionMemoryS = 2;
// Remote entities of unknown size: a bounding sphere of this radius (an aircraft), a munition's.
inline constexpr double kDefaultRadiusM = 6, kMunitionRadiusM = 1.5;

// DIS platform damage (appearance bits 3-4), worst last.
enum class Damage : std::uint8_t { none = 0, slight = 1, moderate = 2, destroyed = 3 };
std::string_view to_string(Damage damage);

// The appearance bits of a damage: damage (3-4), smoke (5-6: 1 from the platform at moderate,
// 2 from the engine too when destroyed) and flaming (15, destroyed).
std::uint32_t appearance_bits(Damage damage);
// The mask of the bits appearance_bits sets.
inline constexpr std::uint32_t kDamageAppearanceMask =
    (std::uint32_t{3} << 3) | (std::uint32_t{3} << 5) | (std::uint32_t{1} << 15);

// One of this node's aircraft in this frame, as the battle needs it.
struct Own {
  pdu::EntityId id;
  std::uint8_t force_id = 1;
  Eigen::Vector3d position_ned_m = Eigen::Vector3d::Zero();
  Eigen::Vector3d velocity_ned_mps = Eigen::Vector3d::Zero();
  Eigen::Quaterniond attitude = Eigen::Quaterniond::Identity();  // body to NED
  double radius_m = kDefaultRadiusM;  // its bounding sphere: half the wing span
  double mass_kg = 0;
  bool flying = true;   // in the exercise and not on the ground
  bool present = true;  // in the exercise: not held in reserve or removed (then nothing here
                        // touches it)
};

// What the battle tells its node, in the order it happened.
struct Report {
  enum class Kind : std::uint8_t {
    fired,       // own aircraft `id` fired at `other` (none: no target), event `event`
    detonation,  // a munition of `id` (the shooter) detonated: `result`, at `other` or none
    hit,         // own aircraft `id` was damaged to `damage` by `other` (the shooter or collider)
    destroyed,   // own aircraft `id` was destroyed, by `other`
    collision,   // own aircraft `id` collided with `other` at `speed_mps` relative speed
    no_lock,     // own aircraft `id`'s missile found no target in its seeker: not fired
    empty,       // own aircraft `id` has no more of `weapon` (or never carried it)
  };
  Kind kind{};
  std::size_t aircraft = 0;  // the own aircraft's index, for every kind but detonation
  pdu::EntityId id;
  pdu::EntityId other = pdu::kNoEntity;
  pdu::EventId event{};
  config::Weapon weapon = config::Weapon::missile;
  Damage damage = Damage::none;
  pdu::DetonationResult result = pdu::DetonationResult::other;
  double miss_m = 0;     // detonation: from its target; hit: from the aircraft
  double speed_mps = 0;  // collision: relative speed
};

// A PDU to send, encoded.
struct Outgoing {
  std::vector<std::byte> bytes;
  pdu::EntityId about;  // the entity it is of (the shooter, the missile, the collider)
};

// What a missile's Entity State PDUs call it.
inline constexpr std::string_view kMissileMarking = "MISSILE";

// A munition in flight, as the pictures need it.
struct MissileView {
  pdu::EntityId id;
  double speed_mps = 0;
  std::uint64_t pdus = 0;  // Entity State PDUs sent of it
  std::uint8_t force_id = 1;
  pdu::EntityType entity_type;
  Eigen::Vector3d position_ned_m = Eigen::Vector3d::Zero();
  Eigen::Quaterniond attitude = Eigen::Quaterniond::Identity();
};

// A detonation and a gun burst as the pictures need them, heard or this node's own.
struct Explosion {
  Eigen::Vector3d position_ned_m = Eigen::Vector3d::Zero();
  double unix_s = 0;
  double radius_m = 10;
};
struct Burst {
  Eigen::Vector3d muzzle_ned_m = Eigen::Vector3d::Zero();
  Eigen::Vector3d velocity_ned_mps = Eigen::Vector3d::Zero();  // of each round at the muzzle
  double unix_s = 0;                                           // the first round's time
  int rounds = 0;
  double interval_s = 0;     // between rounds
  double flight_time_s = 0;  // of each round, then it is spent
};

// Who this node is on the wire, and how its PDUs go out.
struct BattleSettings {
  std::uint16_t site = 1, application = 1;
  pdu::ProtocolVersion protocol_version = pdu::ProtocolVersion::v7;
  std::uint8_t exercise_id = 1;
  dyn::SendPolicy send_policy;  // the missiles' Entity State PDUs follow the aircraft's rules
};

// Counts for summary.json.
struct BattleCounters {
  std::uint64_t shots = 0, missiles_fired = 0, bursts_fired = 0, rounds_fired = 0;
  std::uint64_t detonations_sent = 0, detonations_received = 0;
  std::uint64_t hits_taken = 0, destroyed = 0, collisions = 0;
  std::uint64_t detonations_not_ours = 0;  // naming an entity this node does not own: ignored
};

class Battle {
 public:
  // `aircraft` in the fleet's order; the exercise's specifications carry the weapons and say
  // what a munition heard on the network can do.
  Battle(const config::Exercise& exercise, std::span<const config::AircraftSetup> aircraft,
         const dyn::TangentPlane& plane, const BattleSettings& settings);

  // Own aircraft i fires `weapon` at the next frame (at the aircraft of call sign `target`, or
  // at the seeker's choice when empty).
  void fire(std::size_t i, config::Weapon weapon, std::string target = {});

  // One frame of dt_s at unix_s: the shots asked for, the missiles flown (each detonating at
  // its fuze distance, the ground or the end of its flight), the gun's rounds arriving and the
  // own aircraft checked against every entity and each other for contact over the frame. The
  // PDUs to send go to `out`, what happened to `reports`.
  void frame(double unix_s, double dt_s, std::span<const Own> own, const dis::EntityTable& remote,
             std::vector<Outgoing>& out, std::vector<Report>& reports);

  // A Fire PDU of another node: its burst is drawn.
  void heard_fire(const pdu::Fire& fire, double unix_s);
  // A Detonation PDU of another node: drawn, and what it did to the own aircraft it names (or,
  // naming none, to each within reach), reported.
  void heard_detonation(const pdu::Detonation& detonation, double unix_s, std::span<const Own> own,
                        std::vector<Report>& reports);
  // A Collision PDU of another node: when it names an own aircraft that has not already
  // collided with the issuer, the same rule as for a collision seen here.
  void heard_collision(const pdu::Collision& collision, double unix_s, std::span<const Own> own,
                       std::vector<Outgoing>& out, std::vector<Report>& reports);

  // Own aircraft i as new, for its return to the exercise (a Create Entity): undamaged and with
  // every round and missile of its specification.
  void restore(std::size_t i);
  // Deactivates every missile in flight (the node is leaving): their last PDUs go to `out`.
  void deactivate(double unix_s, std::vector<Outgoing>& out);
  // Marks the missiles' PDUs frozen, or no longer.
  void set_frozen(bool frozen);

  Damage damage(std::size_t i) const { return aircraft_[i].damage; }
  // What aircraft i has left: nullopt when it carries no such weapon.
  std::optional<int> rounds_left(std::size_t i) const;
  std::optional<int> missiles_left(std::size_t i) const;

  std::vector<MissileView> missiles() const;
  // The explosions and bursts still to be drawn at unix_s (older ones are forgotten).
  std::span<const Explosion> explosions() const { return explosions_; }
  std::span<const Burst> bursts() const { return bursts_; }
  const BattleCounters& counters() const { return counters_; }

 private:
  struct Aircraft {
    pdu::EntityId id;
    pdu::EntityType entity_type;
    const config::Weapons* weapons = nullptr;  // its specification's
    int rounds = 0, missiles = 0;
    Damage damage = Damage::none;
    std::string marking;
    std::optional<Eigen::Vector3d> previous_ned_m;  // last frame's position
  };
  struct Order {
    std::size_t aircraft;
    config::Weapon weapon;
    std::string target;
  };
  // The target a missile is flown at: another node's entity, or one of this node's aircraft.
  struct Target {
    pdu::EntityId id;
    std::optional<std::size_t> own;  // its own index, when it is this node's
  };
  struct Missile {
    pdu::EntityId id;
    pdu::EventId event;
    std::size_t shooter = 0;
    pdu::EntityId shooter_id;
    Target target;
    const config::MissileSpec* spec = nullptr;
    dyn::MissileKinematics kinematics;
    std::optional<Eigen::Vector3d> target_ned_m;  // where the target was last frame
    Eigen::Vector3d target_velocity_ned_mps = Eigen::Vector3d::Zero();
    double flown_s = 0;
    dis::Announcer announcer;
  };
  // A gun round's arrival at an entity it hits, due at unix_s.
  struct Arrival {
    double unix_s = 0;
    pdu::Detonation detonation;
    std::optional<std::size_t> own_target;  // this node's aircraft it hits, if one
  };
  // Where another entity is, now and a frame ago, in NED.
  struct Placed {
    pdu::EntityId id;
    Eigen::Vector3d now_ned_m, before_ned_m;
    Eigen::Quaterniond attitude;  // body to NED
    double radius_m = kDefaultRadiusM;
  };

  // whether the order's aircraft has any of its weapon left; reports `empty` if not
  bool armed(const Order& order, const Own& shooter, std::vector<Report>& reports) const;
  void fire_missile(const Order& order, double unix_s, std::span<const Own> own,
                    const dis::EntityTable& remote, std::vector<Outgoing>& out,
                    std::vector<Report>& reports);
  void fire_gun(const Order& order, double unix_s, double dt_s, std::span<const Own> own,
                const dis::EntityTable& remote, std::vector<Outgoing>& out,
                std::vector<Report>& reports);
  // flies missile m over the frame; true when it detonated (its PDUs sent)
  bool fly(Missile& m, double unix_s, double dt_s, std::span<const Own> own,
           const dis::EntityTable& remote, std::vector<Outgoing>& out,
           std::vector<Report>& reports);
  void detonate(Missile& m, const Eigen::Vector3d& at_ned_m, pdu::DetonationResult result,
                double miss_m, double unix_s, std::span<const Own> own, std::vector<Outgoing>& out,
                std::vector<Report>& reports);
  void check_collisions(double unix_s, double dt_s, std::span<const Own> own,
                        const dis::EntityTable& table, std::vector<Outgoing>& out,
                        std::vector<Report>& reports);
  // own aircraft i touched `other` at this relative speed: its Collision PDU, its damage
  void collide(std::size_t i, const Own& self, const pdu::EntityId& other,
               const Eigen::Vector3d& contact_body_m, double speed_mps, double unix_s,
               std::vector<Outgoing>& out, std::vector<Report>& reports);
  // a detonation's effect on own aircraft i at miss_m by the munition's radii or round count
  void take_detonation(std::size_t i, const pdu::Detonation& d, double miss_m,
                       std::vector<Report>& reports);
  // raises own aircraft i's damage to at least `damage` (never lowers it), reporting it
  void damage(std::size_t i, Damage damage, const pdu::EntityId& by, const pdu::EventId& event,
              double miss_m, std::vector<Report>& reports);
  // a remote entity of `remote` where it is now and was a frame ago; nothing when not finite
  std::optional<Placed> place(const dis::EntityTable& remote, const dis::RemoteEntity& e,
                              double dt_s) const;
  std::optional<std::size_t> own_index(const pdu::EntityId& id, std::span<const Own> own) const;
  const config::MissileSpec* missile_of(const pdu::EntityType& munition) const;
  double radius_of(const pdu::EntityType& type) const;
  pdu::EventId next_event();
  pdu::EntityId next_munition_id(std::span<const Own> own);
  void send(const pdu::Fire& fire, std::vector<Outgoing>& out);
  void send(const pdu::Detonation& detonation, std::vector<Outgoing>& out);
  void forget(double unix_s);
  template <class Pdu>
  Pdu stamped(Pdu pdu, double unix_s) const;

  const config::Exercise& exercise_;
  dyn::TangentPlane plane_;
  BattleSettings settings_;
  std::vector<Aircraft> aircraft_;
  std::vector<Order> orders_;
  std::vector<Missile> missiles_;
  std::vector<Arrival> arrivals_;
  std::vector<Explosion> explosions_;
  std::vector<Burst> bursts_;
  // pairs (own index, other's key) that collided, and when: not counted twice
  std::vector<std::tuple<std::size_t, std::uint64_t, double>> collided_;
  // the collision test's grid (cube key, entity index), reused
  std::vector<std::pair<std::uint64_t, std::uint32_t>> grid_;
  std::uint16_t event_number_ = 0;
  std::uint16_t munition_number_ = pdu::kMaxIdNumber + 1;
  bool frozen_ = false;
  BattleCounters counters_;
};

}  // namespace disnode::battle
