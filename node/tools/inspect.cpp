#include "node/tools/inspect.hpp"

#include <time.h>

#include <Eigen/Core>
#include <cinttypes>
#include <cstdio>
#include <string>
#include <unordered_set>
#include <variant>

#include "config/text.hpp"
#include "dis/dis_mapping.hpp"
#include "dis/management.hpp"
#include "dynamics/dead_reckoning.hpp"
#include "dynamics/geodesy.hpp"
#include "dynamics/units.hpp"
#include "node/io/json_text.hpp"
#include "node/net/address.hpp"
#include "node/net/event_loop.hpp"
#include "node/net/pcap.hpp"
#include "node/net/transport.hpp"
#include "node/net/unix_clock.hpp"
#include "pdu/entity_state.hpp"
#include "pdu/pdu.hpp"
#include "pdu/timestamp.hpp"

namespace disnode::node {

namespace {

// "HH:MM:SS.uuuuuu", UTC, of a UNIX time
std::string time_of_day(double unix_s) {
  const auto whole = static_cast<time_t>(unix_s);
  const auto micros = static_cast<long>((unix_s - static_cast<double>(whole)) * 1e6);
  tm parts{};
  gmtime_r(&whole, &parts);
  char text[32];
  std::snprintf(text, sizeof text, "%02d:%02d:%02d.%06ld", parts.tm_hour, parts.tm_min,
                parts.tm_sec, micros);
  return text;
}

// One JSON line on standard output.
void print_json(const Json& line) {
  std::fputs(json_text(line).c_str(), stdout);
  std::fputc('\n', stdout);
}

int version_of(const pdu::PduHeader& header) {
  return static_cast<int>(header.protocol_version);
}

// the dead-reckoning algorithm of a PDU by its name ("RVB"); one outside 1..9 by its number
std::string dr_name(std::uint8_t wire) {
  if (wire >= 1 && wire <= 9) return dyn::to_string(static_cast<dyn::DrAlgorithm>(wire));
  return std::to_string(wire);
}

Json id_json(const pdu::EntityId& id) {
  return {id.site, id.application, id.entity};
}

// The frozen behaviour's bits by name: "none" or "transmit_updates,process_updates".
std::string behavior_text(pdu::FrozenBehavior behavior) {
  std::string text;
  const auto add = [&](pdu::FrozenBehavior bit, const char* name) {
    if (pdu::has(behavior, bit)) text += (text.empty() ? "" : ",") + std::string(name);
  };
  add(pdu::FrozenBehavior::run_simulation_clock, "run_clock");
  add(pdu::FrozenBehavior::transmit_updates, "transmit_updates");
  add(pdu::FrozenBehavior::process_updates, "process_updates");
  return text.empty() ? "none" : text;
}

// An interaction or simulation management PDU as inspect shows it: a line's words after the
// type's name, and the same facts as JSON fields.
struct Described {
  std::string text;
  Json fields = Json::object();
};

struct Describe {
  Described operator()(const pdu::PduHeader&) const { return {}; }
  Described operator()(const pdu::EntityState&) const { return {}; }
  Described operator()(const pdu::Fire& p) const {
    return {pdu::to_string(p.firing_entity_id) + " at " + pdu::to_string(p.target_entity_id) +
                " munition " + pdu::to_string(p.burst.munition) + " x" +
                std::to_string(p.burst.quantity) + " event " + pdu::to_string(p.event_id) +
                " range " + fixed(p.range_m, 0) + " m",
            {{"firing", id_json(p.firing_entity_id)},
             {"target", id_json(p.target_entity_id)},
             {"munition_id", id_json(p.munition_id)},
             {"munition_type", pdu::to_string(p.burst.munition)},
             {"quantity", p.burst.quantity},
             {"event", pdu::to_string(p.event_id)},
             {"range_m", p.range_m}}};
  }
  Described operator()(const pdu::Detonation& p) const {
    const double miss_m =
        Eigen::Vector3d(p.location_entity_m[0], p.location_entity_m[1], p.location_entity_m[2])
            .norm();
    return {pdu::to_string(p.firing_entity_id) + " at " + pdu::to_string(p.target_entity_id) +
                " event " + pdu::to_string(p.event_id) + " result " +
                std::string(pdu::to_string(p.result)) + ", " + fixed(miss_m, 1) +
                " m from the target",
            {{"firing", id_json(p.firing_entity_id)},
             {"target", id_json(p.target_entity_id)},
             {"munition_id", id_json(p.munition_id)},
             {"event", pdu::to_string(p.event_id)},
             {"result", pdu::to_string(p.result)},
             {"miss_distance_m", miss_m}}};
  }
  Described operator()(const pdu::Collision& p) const {
    const double speed_mps =
        Eigen::Vector3d(p.velocity_ecef_mps[0], p.velocity_ecef_mps[1], p.velocity_ecef_mps[2])
            .norm();
    return {pdu::to_string(p.issuing_entity_id) + " with " + pdu::to_string(p.colliding_entity_id) +
                " event " + pdu::to_string(p.event_id) + " at " + fixed(speed_mps, 1) + " m/s",
            {{"issuing", id_json(p.issuing_entity_id)},
             {"colliding", id_json(p.colliding_entity_id)},
             {"event", pdu::to_string(p.event_id)},
             {"speed_mps", speed_mps},
             {"mass_kg", p.mass_kg}}};
  }
  Described operator()(const pdu::CreateEntity& p) const {
    return request(p.originating_id, p.receiving_id, p.request_id, "");
  }
  Described operator()(const pdu::RemoveEntity& p) const {
    return request(p.originating_id, p.receiving_id, p.request_id, "");
  }
  Described operator()(const pdu::StartResume& p) const {
    return request(p.originating_id, p.receiving_id, p.request_id, "");
  }
  Described operator()(const pdu::StopFreeze& p) const {
    Described d = request(p.originating_id, p.receiving_id, p.request_id,
                          " reason " + std::string(pdu::to_string(p.reason)) + ", frozen " +
                              behavior_text(p.frozen_behavior));
    d.fields["reason"] = pdu::to_string(p.reason);
    d.fields["frozen_behavior"] = behavior_text(p.frozen_behavior);
    return d;
  }
  Described operator()(const pdu::Acknowledge& p) const {
    Described d = request(p.originating_id, p.receiving_id, p.request_id,
                          " " + std::string(pdu::to_string(p.acknowledge_flag)) + ": " +
                              std::string(pdu::to_string(p.response_flag)));
    d.fields["acknowledges"] = pdu::to_string(p.acknowledge_flag);
    d.fields["response"] = pdu::to_string(p.response_flag);
    return d;
  }

  static Described request(const pdu::EntityId& from, const pdu::EntityId& to,
                           std::uint32_t request_id, const std::string& more) {
    return {dis::application_text(from) + " -> " + dis::addressee_text(to) + more + " request " +
                std::to_string(request_id),
            {{"from", dis::application_text(from)},
             {"to", dis::addressee_text(to)},
             {"request_id", request_id}}};
  }
  static std::string fixed(double value, int decimals) {
    char text[48];
    std::snprintf(text, sizeof text, "%.*f", decimals, value);
    return text;
  }
};

// Datagrams and bytes over some time.
struct Tally {
  std::uint64_t pdus = 0;  // every datagram shown: Entity State, other PDU types, malformed
  std::uint64_t bytes = 0;
  std::uint64_t malformed = 0;
  std::uint64_t foreign = 0;  // PDUs of other exercises, not shown
};

// The monitor's state: what it counted and how it prints.
class Monitor {
 public:
  Monitor(const InspectOptions& options, Transport& transport)
      : options_(options), transport_(transport) {}

  // prints one datagram and counts it
  void on_datagram(const Datagram& datagram) {
    const double t_s = unix_s(datagram.received_at);
    const std::string source = to_string(to_ipv4_endpoint(datagram.source));
    const std::size_t size = datagram.bytes.size();

    // longer than the receive buffer: the decoder would see a cut PDU
    if (datagram.truncated) {
      show_malformed(t_s, source, size, "longer than the 8192-byte receive buffer",
                     kMaxDatagramBytes);
      return;
    }
    const pdu::DecodeResult result = pdu::decode_entity_state(datagram.bytes, pdu_);
    const bool header_read = result.status == pdu::DecodeStatus::ok ||
                             result.status == pdu::DecodeStatus::other_pdu_type;
    if (!header_read) {
      show_malformed(t_s, source, size, pdu::to_string(result.status), result.offset);
      return;
    }

    // the exercise filter needs a header
    if (options_.exercise_id && pdu_.header.exercise_id != *options_.exercise_id) {
      ++interval_.foreign;
      ++total_.foreign;
      return;
    }
    if (result.status == pdu::DecodeStatus::other_pdu_type &&
        pdu::is_known_pdu_type(pdu_.header.pdu_type)) {
      const pdu::DecodeResult known = pdu::decode_pdu(datagram.bytes, interaction_);
      if (known.status != pdu::DecodeStatus::ok) {
        show_malformed(t_s, source, size, pdu::to_string(known.status), known.offset);
        return;
      }
      count(size);
      show_interaction(t_s, source, size);
      return;
    }
    count(size);
    if (result.status == pdu::DecodeStatus::other_pdu_type) {
      show_other_pdu(t_s, source, size);
    } else {
      show_entity_state(t_s, source, size);
      interval_entities_.insert(pdu::entity_key(pdu_.entity_id));
      if (all_entities_.size() < kInspectMaxEntities)
        all_entities_.insert(pdu::entity_key(pdu_.entity_id));
    }
  }

  // prints the rates over the last interval and starts the next
  void on_second(double interval_s) {
    transport_.update_drop_count();
    const std::uint64_t dropped = transport_.counters().datagrams_dropped;
    const double pdus_per_s = static_cast<double>(interval_.pdus) / interval_s;
    const double bytes_per_s = static_cast<double>(interval_.bytes) / interval_s;
    const double now_s = unix_now_s();
    if (options_.json) {
      print_json({{"kind", "summary"},
                  {"t", now_s},
                  {"interval_s", interval_s},
                  {"pdus_per_s", pdus_per_s},
                  {"bytes_per_s", bytes_per_s},
                  {"entities", interval_entities_.size()},
                  {"malformed", interval_.malformed},
                  {"foreign", interval_.foreign},
                  {"dropped", dropped - dropped_before_}});
    } else {
      std::printf("-- %s %.2f s: %.0f PDUs/s, %.0f B/s, %s, %" PRIu64 " malformed, %" PRIu64
                  " foreign, %" PRIu64 " dropped\n",
                  time_of_day(now_s).c_str(), interval_s, pdus_per_s, bytes_per_s,
                  config::counted(interval_entities_.size(), "entity", "entities").c_str(),
                  interval_.malformed, interval_.foreign, dropped - dropped_before_);
    }
    std::fflush(stdout);
    interval_ = {};
    interval_entities_.clear();
    dropped_before_ = dropped;
  }

  // prints the totals of the whole run
  void on_end(double listened_s) {
    const std::uint64_t dropped = transport_.counters().datagrams_dropped;
    if (options_.json) {
      print_json({{"kind", "total"},
                  {"duration_s", listened_s},
                  {"pdus", total_.pdus},
                  {"bytes", total_.bytes},
                  {"entities", all_entities_.size()},
                  {"malformed", total_.malformed},
                  {"foreign", total_.foreign},
                  {"dropped", dropped}});
    } else {
      std::printf("== %.2f s: %s, %" PRIu64 " B, %s, %" PRIu64 " malformed, %" PRIu64
                  " foreign, %" PRIu64 " dropped\n",
                  listened_s, config::counted(total_.pdus, "PDU", "PDUs").c_str(), total_.bytes,
                  config::counted(all_entities_.size(), "entity", "entities").c_str(),
                  total_.malformed, total_.foreign, dropped);
    }
    std::fflush(stdout);
  }

 private:
  void count(std::size_t size) {
    ++interval_.pdus;
    ++total_.pdus;
    interval_.bytes += size;
    total_.bytes += size;
  }

  void show_malformed(double t_s, const std::string& source, std::size_t size,
                      std::string_view reason, std::size_t offset) {
    count(size);
    ++interval_.malformed;
    ++total_.malformed;
    const std::string reason_text(reason);
    if (options_.json) {
      print_json({{"kind", "malformed"},
                  {"t", t_s},
                  {"source", source},
                  {"size", size},
                  {"reason", reason_text},
                  {"offset", offset}});
    } else {
      std::printf("%s %s malformed: %s at byte %zu, %zu B\n", time_of_day(t_s).c_str(),
                  source.c_str(), reason_text.c_str(), offset, size);
    }
    std::fflush(stdout);
  }

  void show_other_pdu(double t_s, const std::string& source, std::size_t size) {
    const pdu::PduHeader& h = pdu_.header;
    if (options_.json) {
      print_json({{"kind", "other_pdu"},
                  {"t", t_s},
                  {"source", source},
                  {"size", size},
                  {"version", version_of(h)},
                  {"exercise", h.exercise_id},
                  {"pdu_type", h.pdu_type},
                  {"protocol_family", h.protocol_family}});
    } else {
      std::printf("%s %s PDU type %d family %d v%d ex %d (not decoded), %zu B\n",
                  time_of_day(t_s).c_str(), source.c_str(), h.pdu_type, h.protocol_family,
                  version_of(h), h.exercise_id, size);
    }
    std::fflush(stdout);
  }

  // a Fire, Detonation, Collision or simulation management PDU: who did what to whom
  void show_interaction(double t_s, const std::string& source, std::size_t size) {
    const pdu::PduHeader& h = pdu::header_of(interaction_);
    const std::string name(pdu::to_string(static_cast<pdu::PduType>(h.pdu_type)));
    const Described d = std::visit(Describe{}, interaction_);
    if (options_.json) {
      Json line = {{"kind", "interaction"},
                   {"t", t_s},
                   {"source", source},
                   {"size", size},
                   {"pdu", name},
                   {"version", version_of(h)},
                   {"exercise", h.exercise_id}};
      line.update(d.fields);
      print_json(line);
    } else {
      std::printf("%s %s %s %s v%d ex %d, %zu B\n", time_of_day(t_s).c_str(), source.c_str(),
                  name.c_str(), d.text.c_str(), version_of(h), h.exercise_id, size);
    }
    std::fflush(stdout);
  }

  void show_entity_state(double t_s, const std::string& source, std::size_t size) {
    const pdu::EntityState& p = pdu_;
    const dyn::Geodetic where = dyn::ecef_to_geodetic(
        Eigen::Vector3d(p.location_ecef_m[0], p.location_ecef_m[1], p.location_ecef_m[2]));
    const double speed_mps =
        Eigen::Vector3d(p.linear_velocity_ecef_mps[0], p.linear_velocity_ecef_mps[1],
                        p.linear_velocity_ecef_mps[2])
            .norm();
    const double latitude_deg = where.latitude_rad * kDegPerRad;
    const double longitude_deg = where.longitude_rad * kDegPerRad;
    const double stamp_s = pdu::timestamp_seconds(p.header.timestamp);
    const bool absolute =
        pdu::timestamp_reference(p.header.timestamp) == pdu::TimeReference::absolute;
    const bool deactivated = (p.appearance & dis::kAppearanceDeactivated) != 0;
    const std::string type = pdu::to_string(p.entity_type);
    if (options_.json) {
      print_json({{"kind", "entity_state"},
                  {"t", t_s},
                  {"source", source},
                  {"size", size},
                  {"version", version_of(p.header)},
                  {"exercise", p.header.exercise_id},
                  {"site", p.entity_id.site},
                  {"application", p.entity_id.application},
                  {"entity", p.entity_id.entity},
                  {"marking", json_bytes(p.marking.text())},
                  {"entity_type", type},
                  {"force", p.force_id},
                  {"latitude_deg", latitude_deg},
                  {"longitude_deg", longitude_deg},
                  {"altitude_m", where.altitude_m},
                  {"speed_mps", speed_mps},
                  {"dr_algorithm", dr_name(p.dead_reckoning.algorithm)},
                  {"timestamp_s", stamp_s},
                  {"timestamp_absolute", absolute},
                  {"deactivated", deactivated}});
    } else {
      const std::string marking = json_string(p.marking.text());
      std::printf(
          "%s %s %d:%d:%d %s %s v%d ex %d lat %.7f lon %.7f alt %.1f m speed %.1f m/s dr %s "
          "ts %.6f %s%s, %zu B\n",
          time_of_day(t_s).c_str(), source.c_str(), p.entity_id.site, p.entity_id.application,
          p.entity_id.entity, marking.c_str(), type.c_str(), version_of(p.header),
          p.header.exercise_id, latitude_deg, longitude_deg, where.altitude_m, speed_mps,
          dr_name(p.dead_reckoning.algorithm).c_str(), stamp_s, absolute ? "abs" : "rel",
          deactivated ? " deactivated" : "", size);
    }
    std::fflush(stdout);
  }

  const InspectOptions& options_;
  Transport& transport_;
  pdu::EntityState pdu_;  // decode buffer, reused
  pdu::Pdu interaction_;  // the same, for the other PDUs this library knows
  Tally interval_, total_;
  std::unordered_set<std::uint64_t> interval_entities_;  // bounded by the PDUs of one second
  std::unordered_set<std::uint64_t> all_entities_;       // at most kInspectMaxEntities
  std::uint64_t dropped_before_ = 0;
};

}  // namespace

int inspect(const InspectOptions& options) {
  boost::asio::io_context io;
  Transport transport(io, options.network);
  const StopSignals signals(io);
  std::fprintf(stderr, "inspect: listening on %s:%d via %s\n", options.network.group.c_str(),
               options.network.port, transport.interface_address().to_string().c_str());

  Monitor monitor(options, transport);
  const double listened_s = listen(
      io, transport, options.duration_s, [&](const Datagram& d) { monitor.on_datagram(d); },
      [&](double interval_s) { monitor.on_second(interval_s); });
  monitor.on_end(listened_s);
  return 0;
}

}  // namespace disnode::node
