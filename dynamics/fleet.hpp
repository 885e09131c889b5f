#pragma once
// Many aircraft flown together: the API of `disnode fly` and of the node's frame loop.
//
//   dyn::Fleet fleet;
//   const std::size_t i = fleet.add(spec, initial);   // piloted ones are trimmed here
//   dyn::Controls c = fleet.controls(i);              // the trimmed controls
//   fleet.set_controls(i, c);
//   fleet.advance(1.0 / 60);                          // one frame, every aircraft
//   const dyn::Snapshot s = fleet.snapshot(i);        // every CSV column, SI
//
// Piloted aircraft (status 0) fly the aerodynamic model; autonomous ones (status 1, 2) their
// script (dynamics/scripted_flight.hpp). advance() allocates nothing. An aircraft whose next
// step would make its state non-finite is frozen at its last finite state and never advanced
// again; one whose speed runs away past kRunawaySpeedMps (an untrimmed wreck's fall at long
// frames can) is frozen where it is at the end of the frame, at rest. The ground is flat: an
// aircraft that reaches it at the end of a frame stops there, landed if it came down gently enough
// (kMaxLandingDescentMps, kLandingPitchRad, kMaxLandingBankRad) and crashed otherwise, and is never
// advanced again either.

#include <Eigen/Core>
#include <cstddef>
#include <limits>
#include <utility>
#include <vector>

#include "dynamics/aircraft.hpp"
#include "dynamics/model.hpp"
#include "dynamics/orientation.hpp"
#include "dynamics/scripted_flight.hpp"
#include "dynamics/trim.hpp"

namespace disnode::dyn {

// A ground no aircraft reaches.
inline constexpr double kNoGround = std::numeric_limits<double>::infinity();

// Settings shared by every aircraft of a fleet.
struct FleetOptions {
  bool renormalise_quaternion = false;  // scale q to unit length after each step, besides (8.13)
  // the flat ground's z (m, NED, down): the exercise's terrain at the origin's altitude;
  // kNoGround for none
  double ground_down_m = 0;
};

// What the ground did to an aircraft.
enum class Touchdown {
  none,     // it has not reached the ground
  landed,   // it came down gently and stopped on the ground
  crashed,  // it hit the ground too fast or at a wrong attitude: destroyed
};

// The fastest an aircraft of the model flies, m/s: far beyond every airframe's envelope (the
// A-4's Mach 0.9), so that only a state running away reaches it.
inline constexpr double kRunawaySpeedMps = 1400;

// A touchdown is a landing when the descent rate is at most this (about 10 ft/s, the sink rate
// landing gear is designed for), the pitch inside kLandingPitchRad and the bank at most
// kMaxLandingBankRad; anything else is a crash.
inline constexpr double kMaxLandingDescentMps = 3.0;
inline constexpr double kLandingPitchRad[2] = {-0.0873, 0.3491};  // -5 deg .. 20 deg
inline constexpr double kMaxLandingBankRad = 0.1745;              // 10 deg

// Where and how an aircraft reached the ground.
struct GroundContact {
  Touchdown touchdown = Touchdown::none;
  double time_s = 0;            // fleet time of the frame that reached it
  double descent_rate_mps = 0;  // down speed then
  EulerAngles attitude;         // attitude then
  Eigen::Vector3d position_ned_m = Eigen::Vector3d::Zero();  // where it stopped, on the ground
};

// What one aircraft is doing now; the columns of `disnode fly`'s CSV and more. SI, NED, radians.
struct Snapshot {
  int id = 0;
  Eigen::Vector3d position_ned_m = Eigen::Vector3d::Zero();         // x_n, y_e, z_d
  Eigen::Vector3d velocity_body_mps = Eigen::Vector3d::Zero();      // u, v, w
  Eigen::Vector3d body_rates_rps = Eigen::Vector3d::Zero();         // p, q, r
  Quaternion attitude{1, 0, 0, 0};                                  // q0..q3, body to NED
  EulerAngles euler;                                                // psi, theta, phi, canonical
  double alpha_rad = 0, beta_rad = 0, airspeed_mps = 0;             // alpha, beta, vt
  double rpm = 0, thrust_n = 0;                                     // rpm, thrust
  double elevator_rad = 0, aileron_rad = 0, rudder_rad = 0;         // surface deflections
  double throttle = 0;                                              // 0..1
  Eigen::Vector3d velocity_ned_mps = Eigen::Vector3d::Zero();       // C (u, v, w)
  Eigen::Vector3d acceleration_ned_mps2 = Eigen::Vector3d::Zero();  // d/dt of velocity_ned_mps
  bool frozen = false;                                              // see Fleet::freeze_reason
  Touchdown touchdown = Touchdown::none;  // on the ground: at rest there (velocities 0)
};

// The aircraft of one process and their shared clock.
class Fleet {
 public:
  explicit Fleet(FleetOptions options = {});

  // Adds an aircraft and returns its index; a piloted one is trimmed for level flight at its
  // initial airspeed, altitude and heading unless initial.trim is false, in which case it starts
  // from the initial state with zero controls and rpm. Throws TrimError or ScriptError.
  std::size_t add(const AircraftSpec& spec, const InitialState& initial,
                  OrientationMethod method = OrientationMethod::quaternion);

  // Number of aircraft.
  std::size_t size() const { return aircraft_.size(); }

  // Sets the controls of aircraft i (stick -1..1 and throttle 0..1, clamped); scripted aircraft
  // ignore them. Throws InputError for a non-finite value.
  void set_controls(std::size_t i, const Controls& controls);

  // From now on aircraft i flies the flight model, a scripted one too (from the state it is
  // in), with its engine dead and its surfaces held at `held`'s stick and pedals; set_controls
  // no longer moves it. What becomes of a destroyed aircraft: it falls.
  void disable(std::size_t i, const Controls& held);
  bool disabled(std::size_t i) const { return aircraft_[i].disabled; }

  // Takes aircraft i out of the air: advance() leaves it where it is until restart(i). What a
  // node does with an aircraft that is not in the exercise (held in reserve, or removed).
  void hold(std::size_t i) { aircraft_[i].held = true; }
  bool held(std::size_t i) const { return aircraft_[i].held; }

  // Puts aircraft i back at an initial state as add() would (trimmed, controls and all), from
  // its specification: flying, not held, disabled, frozen or on the ground any more. Throws as
  // add() does, leaving aircraft i as it was.
  void restart(std::size_t i, const AircraftSpec& spec, const InitialState& initial);

  // The controls of aircraft i; right after add() a piloted aircraft's trimmed controls.
  const Controls& controls(std::size_t i) const { return aircraft_[i].controls; }

  // Advances every aircraft that is not frozen or held by one frame of frame_dt_s seconds, in
  // ceil(timestep_factor * Vt) Heun sub-steps each (Fig. 16).
  void advance(double frame_dt_s);

  // Simulated time (s) since the fleet was made.
  double time_s() const { return time_s_; }

  // The state of aircraft i.
  const State& state(std::size_t i) const { return aircraft_[i].state; }

  // The orientation method of aircraft i.
  OrientationMethod method(std::size_t i) const { return aircraft_[i].method; }

  // Everything the CSV and the network need about aircraft i now.
  Snapshot snapshot(std::size_t i) const;

  // Why aircraft i was frozen, or nullptr while it flies.
  const char* freeze_reason(std::size_t i) const { return aircraft_[i].freeze_reason; }

  // Whether and how aircraft i reached the ground.
  const GroundContact& ground_contact(std::size_t i) const { return aircraft_[i].ground; }

 private:
  struct Aircraft {
    int id = 0;
    std::size_t airframe = 0;  // index into airframes_
    OrientationMethod method = OrientationMethod::quaternion;
    Controls controls;
    FrameInputs inputs;  // the air, refreshed every kAirRefreshAltitudeM, and the controls
    State state;
    const char* freeze_reason = nullptr;
    GroundContact ground;
    bool disabled = false;
    bool held = false;
  };
  // a new aircraft at its initial state (trimmed when piloted), and its airframe
  static std::pair<Aircraft, Airframe> prepared(const AircraftSpec& spec,
                                                const InitialState& initial,
                                                OrientationMethod method);
  // the index of this airframe in airframes_, added if new
  std::size_t airframe_index(const Airframe& airframe);
  // the order of order_: by airframe, then method
  auto kept_in_order() const;
  // marks a frozen: its next step would have been non-finite
  static void freeze(Aircraft& a);
  // stops a, which has reached the ground, on it: landed or crashed
  void touch_down(Aircraft& a) const;

  FleetOptions options_;
  std::vector<Airframe> airframes_;  // each distinct airframe once
  std::vector<Aircraft> aircraft_;
  // aircraft indices by airframe, then method: the quaternion-carried aircraft of one airframe
  // are neighbours here and fly kLanes at a time (advance_frame)
  std::vector<std::size_t> order_;
  double time_s_ = 0;
};

}  // namespace disnode::dyn
