#include "node/live/run_logs.hpp"

#include <exception>
#include <system_error>

#include "dynamics/error.hpp"
#include "dynamics/orientation.hpp"
#include "node/io/csv_writer.hpp"
#include "node/io/usage_error.hpp"
#include "node/live/local_flight.hpp"
#include "node/net/area_of_interest.hpp"

namespace disnode::node {

namespace {

// makes dir (and its parents) before the writers open files in it
const std::filesystem::path& made(const std::filesystem::path& dir) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw UsageError(dir.string() + ": cannot create the log directory: " + ec.message());
  return dir;
}

struct LocalRow {
  double unix_s;
  dyn::Snapshot aircraft;
};

struct RemoteRow {
  double unix_s;
  pdu::EntityId id;
  Eigen::Vector3d location_ecef_m;
  Eigen::Quaterniond orientation;
};

struct EventRow {
  double unix_s;
  EventKind kind;
  pdu::EntityId id;
  std::size_t bytes;
  pdu::EventId event;
  pdu::EntityId other;
  std::uint32_t group;  // area of interest: the multicast group joined or left, or 0
};

// an ID as text, or nothing for none (all zero)
template <class Id>
std::string id_text(const Id& id) {
  return id == Id{} ? std::string() : pdu::to_string(id);
}

constexpr auto kLocal = static_cast<std::size_t>(LogFile::local);
constexpr auto kRemote = static_cast<std::size_t>(LogFile::remote);
constexpr auto kEvents = static_cast<std::size_t>(LogFile::events);

}  // namespace

// The rows of one frame; batches are recycled, so their vectors keep their capacity.
struct RunLogs::Batch {
  std::vector<LocalRow> local;
  std::vector<RemoteRow> remote;
  std::vector<EventRow> events;

  std::array<std::uint64_t, 3> rows() const { return {local.size(), remote.size(), events.size()}; }
  bool empty() const { return local.empty() && remote.empty() && events.empty(); }
  void clear() {
    local.clear();
    remote.clear();
    events.clear();
  }
};

// The three CSV files and the conversions done off the frame thread.
class RunLogs::Files {
 public:
  Files(const std::filesystem::path& dir, const dyn::TangentPlane& plane)
      : plane_(plane),
        local_(dir / kLogFileNames[kLocal], state_csv_header()),
        remote_(dir / kLogFileNames[kRemote],
                "t,site,application,entity,x_n,y_e,z_d,psi,theta,phi"),
        events_(dir / kLogFileNames[kEvents],
                "t,kind,site,application,entity,bytes,event,other,group") {}

  // Writes the batch's rows while the files are under the limit; counts what it wrote and left.
  void write(const Batch& batch, std::uint64_t limit_bytes, LogCounts& counts) {
    const auto room = [&] { return bytes() < limit_bytes; };
    for (const LocalRow& row : batch.local) {
      if (!room()) {
        ++counts.dropped_limit[kLocal];
        continue;
      }
      local_.field_fixed6(row.unix_s);
      write_state_fields(local_, row.aircraft);
      local_.end_row();
      ++counts.written[kLocal];
    }
    for (const RemoteRow& row : batch.remote) {
      if (!room()) {
        ++counts.dropped_limit[kRemote];
        continue;
      }
      const Eigen::Vector3d ned = plane_.ned_from_ecef(row.location_ecef_m);
      const dyn::EulerAngles euler =
          dyn::euler_from_quaternion(plane_.attitude_from_orientation(row.orientation));
      remote_.field_fixed6(row.unix_s);
      remote_.field(row.id.site);
      remote_.field(row.id.application);
      remote_.field(row.id.entity);
      for (int k = 0; k < 3; ++k) remote_.field(ned[k]);
      remote_.field(euler.psi_rad);
      remote_.field(euler.theta_rad);
      remote_.field(euler.phi_rad);
      remote_.end_row();
      ++counts.written[kRemote];
    }
    for (const EventRow& row : batch.events) {
      if (!room()) {
        ++counts.dropped_limit[kEvents];
        continue;
      }
      events_.field_fixed6(row.unix_s);
      events_.field(to_string(row.kind));
      events_.field(row.id.site);
      events_.field(row.id.application);
      events_.field(row.id.entity);
      events_.field(static_cast<long long>(row.bytes));
      events_.field(id_text(row.event));
      events_.field(id_text(row.other));
      events_.field(row.group != 0 ? group_text(row.group) : "");
      events_.end_row();
      ++counts.written[kEvents];
    }
    counts.bytes_written = bytes();
  }

  void flush() {
    local_.flush();
    remote_.flush();
    events_.flush();
  }

  std::uint64_t bytes() const { return local_.bytes() + remote_.bytes() + events_.bytes(); }

 private:
  dyn::TangentPlane plane_;
  CsvWriter local_, remote_, events_;
};

std::string_view to_string(EventKind kind) {
  switch (kind) {
    case EventKind::sent:
      return "sent";
    case EventKind::send_error:
      return "send_error";
    case EventKind::received:
      return "received";
    case EventKind::joined:
      return "joined";
    case EventKind::left:
      return "left";
    case EventKind::dropped:
      return "dropped";
    case EventKind::malformed:
      return "malformed";
    case EventKind::refused:
      return "refused";
    case EventKind::crashed:
      return "crashed";
    case EventKind::landed:
      return "landed";
    case EventKind::identity_conflict:
      return "identity_conflict";
    case EventKind::frozen:
      return "frozen";
    case EventKind::resumed:
      return "resumed";
    case EventKind::stopped:
      return "stopped";
    case EventKind::fired:
      return "fired";
    case EventKind::detonation:
      return "detonation";
    case EventKind::hit:
      return "hit";
    case EventKind::destroyed:
      return "destroyed";
    case EventKind::collision:
      return "collision";
    case EventKind::created:
      return "created";
    case EventKind::removed:
      return "removed";
    case EventKind::group_joined:
      return "group_joined";
    case EventKind::group_left:
      return "group_left";
  }
  return "unknown";
}

RunLogs::RunLogs(const std::filesystem::path& dir, const dyn::TangentPlane& plane,
                 std::uint64_t limit_bytes)
    : dir_(made(dir)),
      files_(std::make_unique<Files>(dir, plane)),
      current_(std::make_unique<Batch>()) {
  counts_.bytes_written = files_->bytes();
  writer_ = std::thread([this, limit_bytes] {
    // the writer's loop: a batch at a time, written outside the lock; the writer owns its
    // counts and publishes them after each batch
    LogCounts counts = counts_;
    std::string error;
    std::unique_lock lock(mutex_);
    for (;;) {
      wake_.wait(lock, [this] { return stopping_ || !queue_.empty(); });
      if (queue_.empty()) return;  // stopping, and everything is written
      std::unique_ptr<Batch> batch = std::move(queue_.front());
      queue_.pop_front();
      lock.unlock();

      // after a failure nothing more is written: the rest is counted
      if (error.empty()) {
        try {
          files_->write(*batch, limit_bytes, counts);
        } catch (const std::exception& e) {
          error = e.what();
        }
      } else {
        for (std::size_t f = 0; f < 3; ++f) counts.dropped_write_error[f] += batch->rows()[f];
      }
      batch->clear();

      lock.lock();
      counts_.written = counts.written;
      counts_.dropped_limit = counts.dropped_limit;
      counts_.dropped_write_error = counts.dropped_write_error;
      counts_.bytes_written = counts.bytes_written;
      if (failure_.empty()) failure_ = error;
      spare_.push_back(std::move(batch));
    }
  });
}

RunLogs::~RunLogs() {
  {
    std::lock_guard lock(mutex_);
    stopping_ = true;
  }
  wake_.notify_one();
  if (writer_.joinable()) writer_.join();
}

void RunLogs::local(double unix_s, const dyn::Snapshot& aircraft) {
  current_->local.push_back({unix_s, aircraft});
}

void RunLogs::remote(double unix_s, const pdu::EntityId& id, const Eigen::Vector3d& location_ecef_m,
                     const Eigen::Quaterniond& orientation) {
  current_->remote.push_back({unix_s, id, location_ecef_m, orientation});
}

void RunLogs::event(double unix_s, EventKind kind, const pdu::EntityId& id, std::size_t bytes,
                    const pdu::EventId& event, const pdu::EntityId& other) {
  current_->events.push_back({unix_s, kind, id, bytes, event, other, 0});
}

void RunLogs::group_event(double unix_s, EventKind kind, std::uint32_t group) {
  current_->events.push_back({unix_s, kind, {}, 0, {}, pdu::kNoEntity, group});
}

void RunLogs::end_frame() {
  if (current_->empty()) return;
  {
    std::lock_guard lock(mutex_);
    if (!failure_.empty()) throw RunError(failure_);
    if (queue_.size() >= kLogQueueFrames) {
      // the writer is 2 s behind: this frame's rows are dropped and counted
      const std::array<std::uint64_t, 3> rows = current_->rows();
      for (std::size_t f = 0; f < 3; ++f) counts_.dropped_queue_full[f] += rows[f];
      current_->clear();
      return;
    }
    queue_.push_back(std::move(current_));
    if (!spare_.empty()) {
      current_ = std::move(spare_.back());
      spare_.pop_back();
    }
  }
  wake_.notify_one();
  if (!current_) current_ = std::make_unique<Batch>();
}

void RunLogs::close() {
  end_frame();
  {
    std::lock_guard lock(mutex_);
    stopping_ = true;
  }
  wake_.notify_one();
  if (writer_.joinable()) writer_.join();
  throw_if_failed();
  if (!files_) return;  // closed before
  files_->flush();
  const std::uint64_t bytes = files_->bytes();
  files_.reset();
  std::lock_guard lock(mutex_);
  counts_.bytes_written = bytes;
}

LogCounts RunLogs::counts() const {
  std::lock_guard lock(mutex_);
  return counts_;
}

void RunLogs::throw_if_failed() const {
  std::lock_guard lock(mutex_);
  if (!failure_.empty()) throw RunError(failure_);
}

}  // namespace disnode::node
