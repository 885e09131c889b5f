#include "node/web/seat_protocol.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <string>

#include "config/weapons.hpp"
#include "node/io/usage_error.hpp"
#include "node/live/snapshot.hpp"

namespace disnode::node {
namespace {

// a number in [low, high] at key, or nothing (missing, not a number, out of range)
std::optional<double> number_in(const Json& object, const char* key, double low, double high) {
  const auto found = object.find(key);
  if (found == object.end() || !found->is_number()) return std::nullopt;
  const double v = found->get<double>();
  if (!(v >= low && v <= high)) return std::nullopt;
  return v;
}

}  // namespace

SeatProtocol::SeatProtocol(SeatLink& node, render::View default_view)
    : node_(node),
      default_view_(default_view),
      aircraft_(node.aircraft()),
      pilots_(aircraft_.size()) {}

std::vector<PageMessage> SeatProtocol::open(std::uintptr_t page) {
  views_[page] = {.view = default_view_, .tower_target_id = std::nullopt};
  std::vector<PageMessage> out{view_message(page)};
  for (std::size_t i = 0; i < pilots_.size(); ++i) {
    if (pilots_[i]) {
      out.push_back({page,
                     {{"type", "pilot"},
                      {"aircraft", aircraft_[i].id.entity},
                      {"flown_by", *pilots_[i] == page ? "you" : "another page"}}});
    }
  }
  return out;
}

SeatProtocol::Answer SeatProtocol::take(std::uintptr_t page, std::string_view text) {
  const Json message = Json::parse(text, nullptr, false);
  if (!message.is_object()) return {};

  // {"view": "chase"}: the frames from now on
  if (const auto view = message.find("view"); view != message.end()) {
    if (!view->is_string()) return {};
    const std::optional<render::View> v = render::parse_view(view->get<std::string>());
    if (!v) return {};
    try {
      check_view(*v, any_piloted());
    } catch (const InputError&) {
      return {};  // a cockpit with nobody in it
    }
    views_[page].view = *v;
    return {Outcome::taken, {view_message(page)}};
  }

  // {"select": {"site": s, "application": a, "entity": e}} or {"select": null}: the tower follows
  if (const auto select = message.find("select"); select != message.end()) {
    if (select->is_null()) {
      views_[page].tower_target_id.reset();
      return {Outcome::taken, {}};
    }
    const auto site = number_in(*select, "site", 0, 65535);
    const auto application = number_in(*select, "application", 0, 65535);
    const auto entity = number_in(*select, "entity", 0, 65535);
    if (!site || !application || !entity) return {};
    const pdu::EntityId id{.site = static_cast<std::uint16_t>(*site),
                           .application = static_cast<std::uint16_t>(*application),
                           .entity = static_cast<std::uint16_t>(*entity)};
    // the snapshot's ids: a local aircraft's number, a remote entity's key (WorldView::update)
    std::uint64_t snapshot_id = pdu::entity_key(id);
    for (const SeatAircraft& a : aircraft_) {
      if (pdu::entity_key(a.id) == snapshot_id) snapshot_id = a.scene_id;
    }
    views_[page].tower_target_id = snapshot_id;
    return {Outcome::taken, {}};
  }

  // {"fire": "gun" | "missile", "aircraft": id}: only the page that flies the aircraft fires it
  if (const auto fire = message.find("fire"); fire != message.end()) {
    if (!fire->is_string()) return {};
    const std::optional<config::Weapon> weapon = config::parse_weapon(fire->get<std::string>());
    const std::optional<std::size_t> aircraft = aircraft_of(message);
    if (!weapon || !aircraft) return {};
    if (pilots_[*aircraft] != page) return {Outcome::refused, {}};
    node_.fire(*aircraft, *weapon);
    return {Outcome::fired, {}};
  }

  // {"stick": {"elevator": e, "aileron": a, "rudder": r}, "throttle": t, "aircraft": id}
  const auto stick = message.find("stick");
  if (stick == message.end() || !stick->is_object()) return {};
  const auto elevator = number_in(*stick, "elevator", -1, 1);
  const auto aileron = number_in(*stick, "aileron", -1, 1);
  const auto rudder = number_in(*stick, "rudder", -1, 1);
  if (!elevator || !aileron || !rudder) return {};
  std::optional<double> throttle;
  if (message.contains("throttle")) {
    throttle = number_in(message, "throttle", 0, 1);
    if (!throttle) return {};
  }

  const std::optional<std::size_t> aircraft = aircraft_of(message);
  if (!aircraft) return {};

  // one pilot at a time: another page's stick waits until this one lets go (it was told)
  std::optional<std::uintptr_t>& pilot = pilots_[*aircraft];
  if (pilot && *pilot != page) return {Outcome::refused, {}};
  node_.fly(*aircraft,
            {.elevator = *elevator, .aileron = *aileron, .rudder = *rudder, .throttle = throttle});
  Answer answer{Outcome::flown, {}};
  if (!pilot) {
    pilot = page;
    spdlog::info("web seat: aircraft {} flown from a page", aircraft_[*aircraft].id.entity);
    tell_pilot(*aircraft, answer.messages);
  }
  return answer;
}

std::vector<PageMessage> SeatProtocol::close(std::uintptr_t page) {
  views_.erase(page);
  std::vector<PageMessage> out;
  for (std::size_t i = 0; i < pilots_.size(); ++i) {
    if (pilots_[i] != page) continue;
    pilots_[i].reset();
    node_.release(i);
    spdlog::info("web seat: aircraft {} back on its schedule", aircraft_[i].id.entity);
    tell_pilot(i, out);
  }
  return out;
}

bool SeatProtocol::any_piloted() const {
  return std::any_of(aircraft_.begin(), aircraft_.end(),
                     [](const SeatAircraft& a) { return a.piloted; });
}

std::optional<std::size_t> SeatProtocol::aircraft_of(const Json& message) const {
  std::optional<std::size_t> aircraft;
  std::size_t piloted = 0;
  for (std::size_t i = 0; i < aircraft_.size(); ++i) {
    if (!aircraft_[i].piloted) continue;
    ++piloted;
    if (!message.contains("aircraft") ||
        (message["aircraft"].is_number_integer() &&
         message["aircraft"].get<std::int64_t>() == aircraft_[i].id.entity)) {
      aircraft = i;
    }
  }
  if (!message.contains("aircraft") && piloted != 1) return std::nullopt;
  return aircraft;
}

PageMessage SeatProtocol::view_message(std::uintptr_t page) const {
  // {"type": "view", "view": "map"}: the view of the frames this page gets from now on
  return {page, {{"type", "view"}, {"view", render::view_name(views_.at(page).view)}}};
}

void SeatProtocol::tell_pilot(std::size_t i, std::vector<PageMessage>& out) const {
  // {"type": "pilot", "aircraft": 1, "flown_by": "you" | "another page" | null}
  for (const auto& [page, view] : views_) {
    Json flown_by = nullptr;
    if (pilots_[i]) flown_by = *pilots_[i] == page ? "you" : "another page";
    out.push_back(
        {page, {{"type", "pilot"}, {"aircraft", aircraft_[i].id.entity}, {"flown_by", flown_by}}});
  }
}

}  // namespace disnode::node
