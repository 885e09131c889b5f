#include "node/tools/manage.hpp"

#include <algorithm>
#include <boost/asio/io_context.hpp>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <map>
#include <optional>
#include <variant>

#include "config/exercise.hpp"
#include "config/text.hpp"
#include "dis/management.hpp"
#include "node/io/usage_error.hpp"
#include "node/net/event_loop.hpp"
#include "node/net/transport.hpp"
#include "node/net/unix_clock.hpp"
#include "pdu/pdu.hpp"
#include "pdu/timestamp.hpp"

namespace disnode::node {
namespace {

constexpr const char* kActionNames[] = {"start", "freeze", "resume", "stop", "create", "remove"};

// What one application (or aircraft) said, or that it was heard and has not answered (yet).
struct Answer {
  pdu::EntityId address;     // site:application:0, or an aircraft's site:application:entity
  std::uint32_t request_id;  // of the request it answers: one per address named
  std::optional<pdu::ResponseFlag> response = std::nullopt;
  double after_s = 0;  // from the first request to the acknowledgement
};

bool entity_action(ManageAction action) {
  return action == ManageAction::create || action == ManageAction::remove;
}

pdu::AcknowledgeFlag flag_of(ManageAction action) {
  switch (action) {
    case ManageAction::start:
    case ManageAction::resume:
      return pdu::AcknowledgeFlag::start_resume;
    case ManageAction::freeze:
    case ManageAction::stop:
      return pdu::AcknowledgeFlag::stop_freeze;
    case ManageAction::create:
      return pdu::AcknowledgeFlag::create_entity;
    case ManageAction::remove:
      return pdu::AcknowledgeFlag::remove_entity;
  }
  return pdu::AcknowledgeFlag::stop_freeze;
}

// create and remove name aircraft (remove each one by its number), the others applications
void check_addresses(const ManageOptions& o) {
  const char* action = kActionNames[static_cast<std::size_t>(o.action)];
  if (entity_action(o.action) && o.to.empty()) {
    throw UsageError(std::string("manage ") + action + " needs --to " +
                     (o.action == ManageAction::create ? "SITE:APP:ENTITY (or SITE:APP: its first "
                                                         "held aircraft)"
                                                       : "SITE:APP:ENTITY") +
                     ", the aircraft to " + action);
  }
  for (const pdu::EntityId& to : o.to) {
    if (o.action == ManageAction::remove && to.entity == pdu::kNoIdNumber) {
      throw UsageError("manage remove --to " + dis::application_text(to) +
                       ": name the aircraft, SITE:APP:ENTITY");
    }
    if (!entity_action(o.action) && to.entity != pdu::kNoIdNumber) {
      throw UsageError(std::string("manage ") + action + " --to " + pdu::to_string(to) +
                       ": asks applications, SITE:APP (an entity number is for create and remove)");
    }
  }
}

// The request of an action, addressed to `to`, from `me`.
pdu::Pdu request_of(const ManageOptions& o, const config::NetworkSettings& network,
                    const pdu::EntityId& me, const pdu::EntityId& to, std::uint32_t request_id,
                    double unix_s) {
  pdu::PduHeader header;
  header.protocol_version = network.protocol_version();
  header.exercise_id = network.exercise_id;
  header.timestamp = pdu::encode_timestamp(unix_s, pdu::TimeReference::absolute);
  if (o.action == ManageAction::create) {
    return pdu::CreateEntity{
        .header = header, .originating_id = me, .receiving_id = to, .request_id = request_id};
  }
  if (o.action == ManageAction::remove) {
    return pdu::RemoveEntity{
        .header = header, .originating_id = me, .receiving_id = to, .request_id = request_id};
  }
  if (o.action == ManageAction::start || o.action == ManageAction::resume) {
    pdu::StartResume start;
    start.header = header;  // the encoder writes the type and family
    start.originating_id = me;
    start.receiving_id = to;
    start.real_world_time = dis::clock_time(unix_s);  // at once
    start.simulation_time = dis::clock_time(unix_s);
    start.request_id = request_id;
    return start;
  }
  pdu::StopFreeze stop;
  stop.header = header;
  stop.originating_id = me;
  stop.receiving_id = to;
  stop.real_world_time = dis::clock_time(unix_s);
  stop.reason = o.action == ManageAction::stop ? pdu::StopFreezeReason::termination : o.reason;
  stop.frozen_behavior =
      o.action == ManageAction::stop ? pdu::FrozenBehavior::none : o.frozen_behavior;
  stop.request_id = request_id;
  return stop;
}

std::string response_text(const std::optional<pdu::ResponseFlag>& response) {
  return response ? "acknowledged: " + std::string(pdu::to_string(*response)) : "never answered";
}

}  // namespace

std::optional<ManageAction> manage_action(const std::string& name) {
  for (std::size_t i = 0; i < std::size(kActionNames); ++i) {
    if (name == kActionNames[i]) return static_cast<ManageAction>(i);
  }
  return std::nullopt;
}

int manage(const ManageOptions& options) {
  check_addresses(options);
  const config::Exercise exercise = config::load_exercise(options.exercise);
  const config::NetworkSettings& network = exercise.network;
  boost::asio::io_context io;
  Transport transport(io, network.transport);
  const StopSignals signals(io);

  const pdu::EntityId me = pdu::simulation_address(network.site, options.application);
  const bool everyone = options.to.empty();
  const pdu::EntityId all = pdu::simulation_address(pdu::kAllIdNumbers, pdu::kAllIdNumbers);
  // a request ID of this moment: a retry keeps it, a later manage has another
  const double start_s = unix_s(std::chrono::system_clock::now());
  const auto request_id = static_cast<std::uint32_t>(std::fmod(start_s * 1000.0, 4294967296.0));
  const pdu::AcknowledgeFlag flag = flag_of(options.action);

  // who is awaited: those named (each with a request ID of its own, its answer known by it), or
  // every application heard or answering
  std::map<std::uint64_t, Answer> answers;  // by entity_key of the address
  const auto await = [&](const pdu::EntityId& address, std::uint32_t id) {
    if (pdu::simulation_address(address.site, address.application) == me) return;
    answers.try_emplace(pdu::entity_key(address), Answer{.address = address, .request_id = id});
  };
  for (std::size_t k = 0; k < options.to.size(); ++k) {
    await(options.to[k], request_id + static_cast<std::uint32_t>(k));
  }
  const auto heard = [&](const pdu::EntityId& id) {
    await(pdu::simulation_address(id.site, id.application), request_id);
  };

  std::array<std::byte, pdu::kMaxPduSize> bytes{};
  const auto send_requests = [&](double now_s) {
    const auto send_to = [&](const pdu::EntityId& to, std::uint32_t id) {
      const std::size_t n = pdu::encode_pdu(request_of(options, network, me, to, id, now_s), bytes);
      transport.send(std::span<const std::byte>(bytes.data(), n));
    };
    if (everyone) {
      send_to(all, request_id);
      return;
    }
    for (const auto& [key, answer] : answers) {
      if (!answer.response) send_to(answer.address, answer.request_id);
    }
  };
  const auto all_answered = [&] {
    for (const auto& [key, answer] : answers) {
      if (!answer.response) return false;
    }
    return !answers.empty();
  };
  // every application that sends is heard within a heartbeat: until then, more may come
  const double discovery_s =
      everyone ? std::min(options.timeout_s, network.send_policy.heartbeat_s) : 0;

  const char* action = kActionNames[static_cast<std::size_t>(options.action)];
  std::printf("manage: %s%s to %s of exercise %d on %s:%d, request %u\n", action,
              options.action == ManageAction::freeze
                  ? (" (" + std::string(pdu::to_string(options.reason)) + ")").c_str()
                  : "",
              everyone                        ? "every application"
              : entity_action(options.action) ? "the aircraft named"
                                              : "the applications named",
              network.exercise_id, network.transport.group.c_str(), network.transport.port,
              request_id);
  std::fflush(stdout);
  send_requests(start_s);

  pdu::Pdu incoming;
  double elapsed_s = 0;
  listen(
      io, transport, options.timeout_s,
      [&](const Datagram& d) {
        if (transport.is_own(d)) return;
        if (pdu::decode_pdu(d.bytes, incoming).status != pdu::DecodeStatus::ok) return;
        if (pdu::header_of(incoming).exercise_id != network.exercise_id) return;
        if (const auto* es = std::get_if<pdu::EntityState>(&incoming)) {
          if (everyone) heard(es->entity_id);
        } else if (const auto* ack = std::get_if<pdu::Acknowledge>(&incoming)) {
          if (ack->receiving_id != me || ack->acknowledge_flag != flag) return;
          if (everyone && ack->request_id == request_id) heard(ack->originating_id);
          // the request it answers, of the application that answers
          const auto found = std::find_if(answers.begin(), answers.end(), [&](const auto& a) {
            return a.second.request_id == ack->request_id &&
                   a.second.address.site == ack->originating_id.site &&
                   a.second.address.application == ack->originating_id.application;
          });
          if (found == answers.end() || found->second.response) return;
          found->second.response = ack->response_flag;
          found->second.after_s = unix_s(d.received_at) - start_s;
          if (!everyone && all_answered()) io.stop();
        }
      },
      [&](double interval_s) {
        elapsed_s += interval_s;
        if (all_answered() && elapsed_s >= discovery_s) {
          io.stop();
          return;
        }
        send_requests(start_s + elapsed_s);
      });

  int complied = 0;
  for (const auto& [key, answer] : answers) {
    if (answer.response == pdu::ResponseFlag::able_to_comply) ++complied;
    std::printf("  %-12s %s", dis::addressee_text(answer.address).c_str(),
                response_text(answer.response).c_str());
    if (answer.response) std::printf(" (%.2f s)", answer.after_s);
    std::printf("\n");
  }
  if (answers.empty()) {
    std::printf("manage: no application was heard or answered in %.1f s\n", options.timeout_s);
    return 1;
  }
  std::printf("manage: %d of %zu complied\n", complied, answers.size());
  return complied == static_cast<int>(answers.size()) ? 0 : 1;
}

}  // namespace disnode::node
