#pragma once
// The logs of `disnode run --log DIR`, for experiments and tests. Times are UNIX seconds with
// microsecond resolution, so the logs of several nodes line up.
//   local.csv   truth of the local aircraft, the columns of `disnode fly`
//   remote.csv  t,site,application,entity,x_n,y_e,z_d,psi,theta,phi: each remote entity each
//               frame, as this node draws it (local NED of its exercise origin; radians)
//   events.csv  t,kind,site,application,entity,bytes,event,other
//   summary.json at exit (written by the node)
//
// The frame thread only copies each frame's rows into a batch; a writer thread of the logs'
// own formats and writes them, so that a slow disk never holds up a frame. The queue between
// them is bounded: a batch that finds it full is dropped, and so are rows past the size limit;
// both are counted (LogCounts), never silently lost.

#include <Eigen/Geometry>
#include <array>
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <filesystem>
#include <memory>
#include <mutex>
#include <string>
#include <string_view>
#include <thread>
#include <vector>

#include "dynamics/fleet.hpp"
#include "dynamics/geodesy.hpp"
#include "pdu/entity_state.hpp"

namespace disnode::node {

// Kinds of events.csv. `bytes` is the datagram's size; for `dropped` it is the number of
// datagrams the kernel dropped since the last such event; for `send_error` the size of the PDU
// the kernel refused. `event` is the DIS event ID (site:application:number) of a shot, a
// detonation or a collision, the same in every node's log; `other` the entity on the other side
// (site:application:entity: the target, the shooter, the collider); both empty for the rest.
enum class EventKind {
  sent,
  send_error,
  received,
  joined,
  left,
  dropped,
  malformed,
  refused,
  crashed,            // a local aircraft hit the ground (frozen there, announced destroyed)
  landed,             // a local aircraft came down gently and stopped
  identity_conflict,  // an ESPDU of another sender with this node's site and application
  frozen,             // a Stop/Freeze froze the node (id: who asked)
  resumed,            // a Start/Resume set it going (id: who asked)
  stopped,            // a Stop/Freeze with reason termination ended the run (id: who asked)
  fired,              // a local aircraft fired (other: its target, if one)
  detonation,         // a munition of a local aircraft detonated (other: its target, if one)
  hit,                // a local aircraft was damaged (other: who did it)
  destroyed,          // a local aircraft was destroyed (other: who did it)
  collision,          // a local aircraft collided (other: with what)
  created,            // a Create Entity put a local aircraft in the exercise (other: who asked)
  removed,            // a Remove Entity took it out (other: who asked)
  group_joined,       // area of interest: the node joined a cell's group (group: which)
  group_left,         // and left one
};

std::string_view to_string(EventKind kind);

// The default of --log-limit: all three CSV files together, bytes.
inline constexpr std::uint64_t kDefaultLogLimitBytes = std::uint64_t{1} << 30;

// Frames of rows the queue to the writer holds at most (2 s at 60 Hz).
inline constexpr std::size_t kLogQueueFrames = 120;

// The three CSV files, in the order of LogCounts' arrays.
enum class LogFile : std::uint8_t { local, remote, events };
inline constexpr std::array<std::string_view, 3> kLogFileNames = {"local.csv", "remote.csv",
                                                                  "events.csv"};

// What became of the rows handed to the logs, per file (indexed by LogFile).
struct LogCounts {
  std::array<std::uint64_t, 3> written{};
  std::array<std::uint64_t, 3> dropped_queue_full{};   // the writer had fallen 2 s behind
  std::array<std::uint64_t, 3> dropped_limit{};        // past --log-limit
  std::array<std::uint64_t, 3> dropped_write_error{};  // after a write failed
  std::uint64_t bytes_written = 0;                     // all three files, headers included
};

class RunLogs {
 public:
  // Creates dir if need be, opens the three CSV files and starts the writer; remote rows are
  // written in the NED frame of `plane`. Throws UsageError when the files cannot be created.
  RunLogs(const std::filesystem::path& dir, const dyn::TangentPlane& plane,
          std::uint64_t limit_bytes = kDefaultLogLimitBytes);
  // Stops the writer after what was handed over; errors are lost here: call close() first.
  ~RunLogs();
  RunLogs(const RunLogs&) = delete;
  RunLogs& operator=(const RunLogs&) = delete;

  // Rows of the current frame (copied; formatted later on the writer thread).
  void local(double unix_s, const dyn::Snapshot& aircraft);
  void remote(double unix_s, const pdu::EntityId& id, const Eigen::Vector3d& location_ecef_m,
              const Eigen::Quaterniond& orientation);
  void event(double unix_s, EventKind kind, const pdu::EntityId& id, std::size_t bytes,
             const pdu::EventId& event = {}, const pdu::EntityId& other = pdu::kNoEntity);
  // An area-of-interest event (group_joined, group_left) of a multicast group, host order.
  void group_event(double unix_s, EventKind kind, std::uint32_t group);

  // Hands the current frame's rows to the writer. Throws RunError once the writer has failed
  // (a full disk, say), naming the file.
  void end_frame();

  // Hands over what is left, waits until the writer has written everything and closes the
  // files. Throws RunError when a write failed.
  void close();

  // Rows written and dropped so far; exact after close().
  LogCounts counts() const;

  const std::filesystem::path& dir() const { return dir_; }

 private:
  struct Batch;
  class Files;

  void throw_if_failed() const;

  std::filesystem::path dir_;
  std::unique_ptr<Files> files_;  // used by the writer thread only, until it has stopped
  std::unique_ptr<Batch> current_;

  mutable std::mutex mutex_;  // guards everything below
  std::condition_variable wake_;
  std::deque<std::unique_ptr<Batch>> queue_;
  std::vector<std::unique_ptr<Batch>> spare_;
  bool stopping_ = false;
  std::string failure_;  // the first write error, empty while none
  LogCounts counts_;
  std::thread writer_;
};

}  // namespace disnode::node
