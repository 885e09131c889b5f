#pragma once
// `disnode manage`: the instructor's simulation management. Sends Start/Resume or Stop/Freeze to
// every application of an exercise (or to those named), or Create/Remove Entity to the aircraft
// named, sends it again each second to those that have not acknowledged, and reports who
// acknowledged, who could not comply and who never answered.

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "pdu/header.hpp"
#include "pdu/simulation_management.hpp"

namespace disnode::node {

enum class ManageAction : std::uint8_t { start, freeze, resume, stop, create, remove };

struct ManageOptions {
  std::filesystem::path exercise;  // its [network]: group, port, interface, exercise, site
  ManageAction action = ManageAction::freeze;
  // freeze's reason (stop's is termination, and start and resume carry none)
  pdu::StopFreezeReason reason = pdu::StopFreezeReason::recess;
  // what a frozen application still does
  pdu::FrozenBehavior frozen_behavior =
      pdu::FrozenBehavior::transmit_updates | pdu::FrozenBehavior::process_updates;
  // the applications asked, each site:application:0, or for create and remove the aircraft,
  // site:application:entity (create: entity 0, the application's first held aircraft); none:
  // every application (0xFFFF:0xFFFF), and those heard or answering are the ones awaited
  std::vector<pdu::EntityId> to;
  double timeout_s = 10.0;            // give up on the silent ones after this long
  std::uint16_t application = 65533;  // the manager's own application number, at the site
};

// The action of a name (start, freeze, resume, stop, create, remove), or nullopt.
std::optional<ManageAction> manage_action(const std::string& name);

// Sends the request, waits for the acknowledgements and prints them; 0 when every application
// asked complied, 1 otherwise. Throws InputError on a bad exercise file or network settings,
// UsageError when --to does not suit the action (create and remove need it, naming aircraft;
// the others name applications).
int manage(const ManageOptions& options);

}  // namespace disnode::node
