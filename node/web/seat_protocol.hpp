#pragma once
// The web seat's WebSocket protocol without the sockets (docs/web.md, "Messages"): what each
// open page asked for (its view, the entity its tower follows), which page flies which aircraft
// (one pilot at a time), and the messages each page is told in answer. The server hands it every
// page's opening, text message and closing, and sends what it returns; the node is reached
// through SeatLink only.

#include <cstdint>
#include <optional>
#include <string_view>
#include <unordered_map>
#include <vector>

#include "node/io/json_text.hpp"
#include "node/live/seat_link.hpp"
#include "render/snapshot.hpp"

namespace disnode::node {

// The frames one page asks for: its view and, for the tower, the entity it follows (a snapshot
// id, see WorldView::update), or none: down the runway.
struct PageView {
  render::View view = render::View::cockpit;
  std::optional<std::uint64_t> tower_target_id;
  bool operator==(const PageView&) const = default;
};

// A message for one page: the page's key and the JSON it is sent.
struct PageMessage {
  std::uintptr_t page = 0;
  Json message;
};

class SeatProtocol {
 public:
  // What became of a page's message.
  enum class Outcome {
    flown,    // a stick that flies its aircraft
    fired,    // a shot from the page that flies its aircraft
    refused,  // a stick for an aircraft another page flies (this page was told before), or a
              // shot from a page that does not fly it
    taken,    // a view or a tower target
    bad,      // not JSON, not a message, or a value out of range
  };
  struct Answer {
    Outcome outcome = Outcome::bad;
    std::vector<PageMessage> messages;  // to send, in order
  };

  // Pages open in `default_view`; the node's aircraft are read once.
  SeatProtocol(SeatLink& node, render::View default_view);

  // A page opened: it is told its view and who flies each aircraft that is flown.
  std::vector<PageMessage> open(std::uintptr_t page);
  // A page's text message: {"view": ...}, {"select": ...}, {"fire": ..., "aircraft": ...} or
  // {"stick": ..., "throttle": ..., "aircraft": ...}; flies the node through SeatLink::fly and
  // fires through SeatLink::fire.
  Answer take(std::uintptr_t page, std::string_view text);
  // A page closed: the aircraft it flew go back to their schedules, and the pages left are told.
  std::vector<PageMessage> close(std::uintptr_t page);

  // Each open page's view.
  const std::unordered_map<std::uintptr_t, PageView>& views() const { return views_; }
  // Whether a page flies local aircraft i.
  bool flown(std::size_t i) const { return pilots_[i].has_value(); }
  std::size_t aircraft_count() const { return aircraft_.size(); }
  // Whether one of the aircraft is piloted (the cockpit view needs one).
  bool any_piloted() const;

 private:
  // the piloted aircraft a stick or a shot names by its "aircraft" (entity number), or without
  // one the node's only piloted aircraft; nothing when it names none
  std::optional<std::size_t> aircraft_of(const Json& message) const;
  // {"type": "view", ...} for `page`
  PageMessage view_message(std::uintptr_t page) const;
  // {"type": "pilot", ...} about aircraft i, for every open page
  void tell_pilot(std::size_t i, std::vector<PageMessage>& out) const;

  SeatLink& node_;
  render::View default_view_;
  std::vector<SeatAircraft> aircraft_;
  std::unordered_map<std::uintptr_t, PageView> views_;  // per open page
  std::vector<std::optional<std::uintptr_t>> pilots_;   // per local aircraft: the page flying it
};

}  // namespace disnode::node
