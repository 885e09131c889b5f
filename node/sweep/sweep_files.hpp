#pragma once
// The files of a `disnode sweep` directory (docs/network-load.md): their CSV headers, the
// manifest's bounds, and how they are written (under a temporary name, renamed when whole).

#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

namespace disnode::node {

inline constexpr std::string_view kResultsHeader =
    "config,dr_algorithm,position_threshold_m,orientation_threshold_deg,rate_change_threshold_dps,"
    "heartbeat_s,fixed_rate_hz,loss,latency_ms,jitter_ms,duplicate,reorder,aoi_cell_m,"
    "aoi_radius_m,entity,marking,pdus,pdus_per_s,bytes_per_s,peak_pdus_per_s,peak_bytes_per_s,"
    "held_fraction,rms_position_error_m,max_position_error_m,rms_orientation_error_deg,"
    "max_orientation_error_deg";
// results.csv's column of the DIS entity number ("all" in a configuration's last row)
inline constexpr std::size_t kResultsEntityColumn = 14;
inline constexpr std::string_view kTimelineHeader = "config,t,entity,reason";
// receivers.csv: what each receiving node (each of the scenario's own aircraft) hears
inline constexpr std::string_view kReceiversHeader =
    "config,entity,marking,received_pdus_per_s,received_bytes_per_s,received_fraction,"
    "groups_held_mean,groups_held_max";
// cells.csv: each cell's traffic (area of interest)
inline constexpr std::string_view kCellsHeader =
    "config,cell_north,cell_east,group,pdus_per_s,bytes_per_s";

// The largest sweep.json --merge reads, bytes.
inline constexpr std::uintmax_t kMaxManifestBytes = 1u << 20;
// The largest CSV file of a part --merge reads, bytes, and its longest line.
inline constexpr std::uintmax_t kMaxPartCsvBytes = std::uintmax_t{1} << 40;
inline constexpr std::size_t kMaxCsvLineBytes = 4096;

// A hash of a scenario file's bytes, as sweep.json's scenario_hash holds it: FNV-1a 64, 16 hex
// digits. It tells parts of one sweep from parts of an edited scenario.
std::string scenario_hash(std::string_view text);

// Files written under DIR/NAME.partial and renamed to DIR/NAME by commit(), all at the end: a
// failure (a full disk, a bad part) leaves no half-written file under a final name. The
// temporary files left when it goes uncommitted are removed.
class PartialFiles {
 public:
  explicit PartialFiles(std::filesystem::path dir) : dir_(std::move(dir)) {}
  ~PartialFiles();
  PartialFiles(const PartialFiles&) = delete;
  PartialFiles& operator=(const PartialFiles&) = delete;

  // Where to write NAME until commit().
  std::filesystem::path path(const std::string& name);
  // Renames every file to its final name; throws RunError if one cannot be.
  void commit();

 private:
  std::filesystem::path dir_;
  std::vector<std::string> names_;
  bool committed_ = false;
};

// Writes text to a path (a PartialFiles path); throws RunError if it cannot.
void write_text(const std::filesystem::path& path, std::string_view text);

}  // namespace disnode::node
