#pragma once
// One disnode process in an exercise: it flies its local aircraft, sends their Entity State PDUs
// as the send policy says, takes everyone else's from the network and dead-reckons them each
// frame. Node::frame() is one frame and Node::take_waiting() takes what arrived between frames;
// node/run.cpp calls them from its event loop in real time.

#include <array>
#include <cstdint>
#include <filesystem>
#include <limits>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "config/exercise.hpp"
#include "dis/announcer.hpp"
#include "dis/entity_table.hpp"
#include "dynamics/geodesy.hpp"
#include "dynamics/send_policy.hpp"
#include "node/battle/battle.hpp"
#include "node/io/json_text.hpp"
#include "node/live/local_flight.hpp"
#include "node/live/log_throttle.hpp"
#include "node/live/node_options.hpp"
#include "node/live/render_output.hpp"
#include "node/live/run_logs.hpp"
#include "node/live/seat_link.hpp"
#include "node/live/world_view.hpp"
#include "node/net/area_of_interest.hpp"
#include "node/net/transport.hpp"
#include "pdu/entity_state.hpp"
#include "pdu/pdu.hpp"

namespace disnode::node {

// Most datagrams one frame takes off the socket; the rest wait for the next frame.
inline constexpr std::size_t kMaxDatagramsPerFrame = 20000;

// Running totals of one node, reported in summary.json.
struct NodeCounters {
  std::uint64_t frames = 0;
  std::uint64_t late_frames = 0;     // started more than one frame period after their time
  std::uint64_t frames_skipped = 0;  // passed while the process was held up: never run
  std::uint64_t pdus_sent = 0, bytes_sent = 0;
  std::uint64_t send_errors = 0;  // PDUs the kernel refused (EAGAIN, ENOBUFS): sent again later
  std::uint64_t pdus_received = 0, bytes_received = 0;  // ESPDUs of this exercise from others
  std::uint64_t malformed = 0;                          // datagrams that do not decode
  std::uint64_t dropped = 0;                            // lost in the socket buffer (kernel count)
  std::uint64_t refused = 0;                            // new entities past the entity limit
  std::uint64_t foreign = 0;                            // PDUs of other exercises
  std::uint64_t other_pdu_types = 0;  // PDUs of this exercise that are not Entity State
  std::uint64_t own = 0;  // this node's own datagrams heard back (from its sending socket)
  std::uint64_t identity_conflicts = 0;  // PDUs of another sender with this node's site:application
  std::uint64_t duplicates = 0, stale = 0;
  std::uint64_t future_timestamps = 0;    // stamped too far ahead of this clock: refused
  std::uint64_t bad_entity_ids = 0;       // a 0, 0xFFFE or 0xFFFF in site, application or entity
  std::uint64_t management_requests = 0;  // simulation management PDUs addressed to this node
  std::uint64_t acknowledgements_sent = 0;
  std::uint64_t updates_ignored_frozen = 0;  // ESPDUs (and interactions) not processed frozen
  std::uint64_t interactions_received = 0;   // Fire, Detonation and Collision PDUs of others
  std::uint64_t entities_created = 0, entities_removed = 0;  // local aircraft, by request
};

// Whether and how the node is frozen by simulation management (Stop/Freeze, Start/Resume).
struct FreezeState {
  bool frozen = false;
  pdu::FrozenBehavior behavior = pdu::FrozenBehavior::none;  // what a frozen node still does
  double since_unix_s = 0;                                   // when the freeze began
  double frozen_s = 0;  // time spent frozen, the freezes before this one
  std::uint64_t freezes = 0;
  // a Stop/Freeze with reason termination ends the run: its reason and who sent it
  std::optional<std::string> stopped_by;
};

// What the node remembers of a remote entity for its summary, also after it left.
struct RemoteRecord {
  pdu::EntityId id;
  std::string marking;
  std::uint64_t pdus = 0;
  double first_seen_unix_s = 0, last_seen_unix_s = 0;
  std::string state = "present";  // present, timed out, deactivated
  dis::DrErrorStats error;
  // what its earlier stays added, when it left and came back (a restarted node)
  std::uint64_t earlier_pdus = 0;
  dis::DrErrorStats earlier_error;
};

class Node : public SeatLink {
 public:
  // Sets up the local aircraft, the socket (on the event loop `io`) and the logs. Throws an
  // InputError (config::ParseError, dyn::TrimError, TransportError, UsageError) on bad input.
  Node(boost::asio::io_context& io, const config::Exercise& exercise, const NodeOptions& options);

  // One frame at UNIX time unix_s, `frames` frame periods after the last one (more than one
  // when frames were skipped: the local aircraft fly through them, with no PDUs and no log
  // rows): dead-reckons the remote entities and drops the silent ones, takes what the network
  // brought, advances the local aircraft and sends what the send policy says, hands the rows to
  // the logs. Throws RunError when the logs failed.
  void frame(double unix_s, std::uint64_t frames = 1);

  // Takes every datagram waiting on the socket (at most kMaxDatagramsPerFrame), placing
  // reports at the last frame's time; for the event loop, between frames.
  void take_waiting();

  // Sends each local aircraft's last ESPDU, marked deactivated, so peers drop it at once;
  // waits a little for a full socket buffer rather than lose one.
  void deactivate(double unix_s);

  // Closes the logs and writes summary.json into the log directory (if any). Throws RunError
  // when a log or the summary cannot be written.
  void finish(double unix_s);

  // Whether a Stop/Freeze with reason termination has asked the run to end.
  bool stop_requested() const { return freeze_.stopped_by.has_value(); }
  const FreezeState& freeze_state() const { return freeze_; }

  // Counts a frame that started more than one frame period after its time.
  void count_late_frame() { ++counters_.late_frames; }
  // Counts frames that passed while the process was held up and were never run.
  void count_skipped_frames(std::uint64_t n) { counters_.frames_skipped += n; }

  // What summary.json holds, as of UNIX time unix_s (live for the web seat); "log" only with logs.
  // "remote" holds the records of `remote` only (the web seat's pages of the history).
  Json summary(double unix_s, HistoryRange remote = {}) const override;
  // Remote entities in the history (summary's "remote", whole).
  std::size_t history_size() const override { return history_.size(); }

  // --- the seat's view of the node (SeatLink) ---
  std::vector<SeatAircraft> aircraft() const override;
  void fly(std::size_t i, const PilotInput& input) override;
  void release(std::size_t i) override;
  void fire(std::size_t i, config::Weapon weapon) override;
  std::uint64_t frames() const override { return counters_.frames; }
  void snapshot(double unix_s, const SeatDetail& detail, SeatSnapshot& world) override;

  const NodeCounters& counters() const { return counters_; }
  const dis::EntityTable& entities() const { return table_; }
  const LocalFlight& flight() const { return flight_; }
  LocalFlight& flight() { return flight_; }
  const dis::Announcer& announcer() const { return announcer_; }
  const battle::Battle& battle() const { return battle_; }
  const dyn::TangentPlane& plane() const override { return plane_; }
  Transport& transport() { return transport_; }
  // Frame period, s.
  double frame_step_s() const { return frame_step_s_; }

 private:
  void receive(const Datagram& datagram, double unix_s);
  // a simulation management PDU of this exercise (already decoded into management_): carried
  // out and acknowledged if it is addressed to this node
  void obey(const Datagram& datagram, double unix_s);
  // a Stop/Freeze or Start/Resume carried out, from the address `from`; the answer
  pdu::ResponseFlag stop_or_freeze(const pdu::StopFreeze& stop, const std::string& from,
                                   double unix_s);
  pdu::ResponseFlag start_or_resume(const pdu::StartResume& start, const std::string& from,
                                    double unix_s);
  // a Create or Remove Entity carried out; the answer
  template <class Request>
  pdu::ResponseFlag create_or_remove(const Request& request, const std::string& from,
                                     double unix_s);
  // the local aircraft a Create (held ones) or Remove (present ones) Entity names by its
  // receiving ID's entity number: that one; every one for 0xFFFF; for a create, 0 (the
  // application itself) names the first held in the file's order
  std::vector<std::size_t> addressed(std::uint16_t entity, bool held) const;
  // why a Create (create) or Remove Entity naming `entity` found no aircraft to act on
  std::string refusal_reason(std::uint16_t entity, bool create) const;
  void freeze(pdu::FrozenBehavior behavior, double unix_s);
  void resume(double unix_s);
  // the announcer's PDUs and the views marked frozen, or no longer
  void set_views_frozen(bool frozen);
  void acknowledge(const pdu::PduHeader& request, const pdu::EntityId& asker,
                   pdu::AcknowledgeFlag flag, pdu::ResponseFlag response, std::uint32_t request_id,
                   double unix_s);
  // reports, logs and announces the aircraft that reached the ground since the last frame
  void note_ground_contacts(double unix_s);
  // a Fire, Detonation or Collision PDU of this exercise (already decoded into decoded_)
  void heard(double unix_s);
  // the local aircraft this frame, into snapshots_ and (as the battle sees them) own_
  void place_own();
  void place_own(std::size_t i);
  // sends the battle's PDUs and carries out and logs what it reported
  void carry_out(double unix_s);
  void report(const battle::Report& r, double unix_s);
  // sends aircraft i's PDU; false (counted, logged) when the kernel refused it
  bool send(std::size_t i, std::span<const std::byte> pdu, double unix_s);
  // sends a PDU about entity `about` (counted, logged) to the exercise's group, or to `group`
  bool send(const pdu::EntityId& about, std::span<const std::byte> pdu, double unix_s,
            std::optional<std::uint32_t> group = std::nullopt);
  // area of interest: the group of aircraft i's cell now; the groups joined and left for the
  // aircraft where they are
  std::uint32_t group_of(std::size_t i) const;
  void update_interest(double unix_s);
  void note_left(const dis::RemoteEntity& e, double unix_s, const char* state);
  RemoteRecord& record(const dis::RemoteEntity& e, double unix_s);
  void write_summary(const std::filesystem::path& path, double unix_s) const;

  config::NetworkSettings network_;
  double frame_step_s_;
  dyn::TangentPlane plane_;
  LocalFlight flight_;
  dis::Announcer announcer_;
  Transport transport_;
  dis::EntityTable table_;
  battle::Battle battle_;
  std::vector<dyn::Snapshot> snapshots_;  // the local aircraft this frame
  std::vector<battle::Own> own_;          // the same, for the battle
  std::vector<battle::Outgoing> outbox_;  // the battle's PDUs, sent at the end of the frame
  std::vector<battle::Report> reports_;   // what it reported, carried out then
  std::unique_ptr<RunLogs> logs_;
  std::unique_ptr<RenderWorker> render_;
  std::optional<WorldView> world_view_;         // --render's
  WorldView seat_view_{render::View::cockpit};  // the seat's snapshots (its pages pick the view)
  double render_period_s_ = 0, next_render_s_ = 0;
  NodeCounters counters_;
  std::uint64_t dropped_logged_ = 0;
  std::map<std::uint64_t, RemoteRecord> history_;  // every remote entity seen, bounded
  std::uint64_t history_overflow_ = 0;             // entities the history had no room for
  RemoteRecord spare_record_;
  pdu::EntityState incoming_;  // decode buffer, reused
  pdu::Pdu decoded_;           // the same, for the PDUs that are not Entity State PDUs
  FreezeState freeze_;
  // area of interest, when the exercise has one: the groups held, the group each aircraft's last
  // PDU went to, the counts for the summary
  std::optional<Interest> interest_;
  std::vector<std::optional<std::uint32_t>> sent_group_;
  std::vector<Eigen::Vector3d> interest_positions_;
  std::vector<std::uint32_t> joins_, leaves_;
  struct {
    std::uint64_t joins = 0, leaves = 0, join_failures = 0;
    std::size_t held_max = 0;
  } area_;
  double next_interest_unix_s_ = 0;
  bool listen_to_cells_ = true;
  double start_unix_s_ = 0;
  double table_unix_s_ = 0;  // the time the remote entities' tracks are at: the last frame's
  bool started_ = false;
  // the log lines a peer can make the node write, each kind once a second at most
  LogThrottle malformed_log_, conflict_log_, future_log_, joined_log_, left_log_, fire_log_,
      refusal_log_, join_log_;
};

}  // namespace disnode::node
