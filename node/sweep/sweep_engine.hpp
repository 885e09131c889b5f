#pragma once
// The simulation of `disnode sweep`, in simulated time. The owners' truth does not depend on the
// send policy, so it is flown once (TruthFlight) into blocks of frames that every configuration
// then reads (ConfigurationRun): the node's send policy and encoder (Announcer), a simulated
// network per aircraft (SimulatedLink), the decoder and the receiver's dead reckoning
// (EntityTable), with the error measured every frame against the truth, and what each receiving
// node would hear (ListenerLoads).

#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "config/exercise.hpp"
#include "dis/announcer.hpp"
#include "dis/entity_table.hpp"
#include "dynamics/dr_error_pair.hpp"
#include "dynamics/send_policy.hpp"
#include "node/live/local_flight.hpp"
#include "node/sweep/listener_loads.hpp"
#include "node/sweep/simulated_network.hpp"
#include "node/sweep/sweep_grid.hpp"
#include "pdu/entity_state.hpp"

namespace disnode::node {

// Bytes a frame carries besides the PDU: UDP 8, IPv4 20, Ethernet II header 14.
inline constexpr std::size_t kFrameOverheadBytes = 8 + 20 + 14;

// Where an aircraft is and how it is turned at one frame: what every configuration reads every
// frame (the send rules' dead-reckoning error, the receiver's error), in one cache line.
struct TruthPose {
  Eigen::Vector3d location_ecef_m = Eigen::Vector3d::Zero();
  Eigen::Quaterniond orientation = Eigen::Quaterniond::Identity();  // body to ECEF
};

// The rest of an aircraft's truth at one frame: what only a send or the rate-change rule reads.
struct TruthMotion {
  Eigen::Vector3d velocity_ecef_mps = Eigen::Vector3d::Zero();
  Eigen::Vector3d acceleration_ecef_mps2 = Eigen::Vector3d::Zero();
  Eigen::Vector3d body_rates_rps = Eigen::Vector3d::Zero();
};

// The truth of every aircraft over consecutive frames, in the DIS world frame (ECEF), as two
// arrays indexed [frame * aircraft + i]: the poses, apart from the rest.
struct TruthBlock {
  // bytes one aircraft-frame takes
  static constexpr std::size_t kBytesPerAircraftFrame =
      sizeof(TruthPose) + sizeof(TruthMotion) + sizeof(Eigen::Vector3d);

  long first_frame = 0;
  std::size_t frames = 0;
  std::size_t aircraft = 0;
  std::vector<double> time_s;  // [frame]
  std::vector<TruthPose> pose;
  std::vector<TruthMotion> motion;
  std::vector<Eigen::Vector3d> position_ned_m;  // on the exercise's tangent plane (the cells')

  // Aircraft i's whole truth at a frame of the block.
  dyn::EntityTruth at(std::size_t frame, std::size_t i) const;
};

// The exercise's aircraft flown frame by frame, as `disnode fly` flies them.
class TruthFlight {
 public:
  // Throws config::ParseError, dyn::TrimError or dyn::ScriptError.
  TruthFlight(const config::Exercise& exercise, double rate_hz);

  // Fills `block` with the next `frames` frames (the first call starts at frame 0, the
  // initial state).
  void fly(std::size_t frames, TruthBlock& block);

  const LocalFlight& flight() const { return flight_; }
  double frame_step_s() const { return frame_step_s_; }

 private:
  LocalFlight flight_;
  dyn::TangentPlane plane_;
  double frame_step_s_;
  long next_frame_ = 0;
};

// The busiest second of some sends: the most PDUs, and the most bytes, sent in frames less than
// one second apart (a window of ceil(rate_hz) frames).
struct BusiestSecond {
  std::uint64_t pdus = 0, bytes = 0;
};

// What a configuration measured for one aircraft.
struct AircraftLoad {
  std::uint64_t pdus = 0;         // every PDU the owner sent, the first included
  std::uint64_t frame_bytes = 0;  // their frames on the wire (kFrameOverheadBytes each more)
  dis::DrErrorStats error;        // the receiver against the truth, every frame it drew it
  dyn::DrAlgorithm algorithm = dyn::DrAlgorithm::rvb;
};

// One send: when, whose, why, how large on the wire.
struct SendEvent {
  double t_s = 0;
  std::uint32_t aircraft = 0;  // index in the flight
  dyn::SendReason reason = dyn::SendReason::none;
  std::uint16_t frame_bytes = 0;
};

// One configuration over the whole run, fed block by block.
class ConfigurationRun {
 public:
  // The flight's aircraft under this configuration (the exercise's [network] identity and DIS
  // version); the link of each aircraft is seeded from (seed, configuration, entity). With
  // heartbeat_stagger, aircraft i of n sends its first heartbeat heartbeat_s i / n early. The
  // first `listeners` aircraft are receiving nodes (ListenerLoads); with an area of interest
  // an aircraft that crosses into another cell's group sends at once, as a node's does.
  ConfigurationRun(const TruthFlight& truth, const config::NetworkSettings& network,
                   const Configuration& configuration, std::uint64_t seed,
                   bool heartbeat_stagger = false, std::size_t listeners = 0);

  // Every frame of the block, in order.
  void run(const TruthBlock& block);
  // After the last block: the listeners' loads are whole.
  void finish() { listeners_.finish(); }

  std::span<const AircraftLoad> loads() const { return loads_; }
  // The busiest second of each aircraft's sends and, last, of all of them together, from the
  // timeline.
  std::vector<BusiestSecond> busiest_seconds() const;
  // Frames run so far: an aircraft the receiver held all along has error.samples of them.
  std::uint64_t frames() const { return frames_; }
  const std::vector<SendEvent>& timeline() const { return timeline_; }
  const SimulatedLink& link(std::size_t i) const { return links_[i]; }
  const Configuration& configuration() const { return configuration_; }
  const ListenerLoads& listeners() const { return listeners_; }

 private:
  void frame(const TruthBlock& block, std::size_t k);
  // adds the errors of terms_ to the loads: dyn::position_error_m and orientation_error_rad,
  // bit for bit, two entities at a time (dyn::dr_errors)
  void add_errors();

  Configuration configuration_;
  config::NetworkSettings network_;
  double frame_step_s_;
  long window_frames_;  // frames in one second
  dis::Announcer announcer_;
  std::vector<SimulatedLink> links_;
  std::vector<std::uint8_t> link_busy_;  // links_[i] may hold datagrams in flight
  dis::EntityTable receiver_;
  std::vector<std::uint32_t> aircraft_of_entity_;  // aircraft id (aircraft_id) -> index
  ListenerLoads listeners_;
  std::vector<std::optional<Cell>> sent_cell_;  // area of interest: each aircraft's last send's
  std::vector<AircraftLoad> loads_;
  std::uint64_t frames_ = 0;
  std::vector<SendEvent> timeline_;
  // an aircraft that sends in this frame; with area of interest, its cell and whether its group
  // is another than its last send's
  struct Sending {
    std::uint32_t aircraft;
    bool crossed;
    Cell cell;
  };
  std::vector<Sending> sending_;
  std::vector<dyn::DrErrorTerms> terms_;      // the receiver's entities in this frame
  std::vector<std::uint32_t> term_aircraft_;  // the aircraft of each
  std::vector<dyn::DrError> errors_;          // of each
  pdu::EntityState incoming_;
};

}  // namespace disnode::node
