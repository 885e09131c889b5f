#include "node/web/web_world.hpp"

#include <algorithm>
#include <bit>
#include <cassert>
#include <cmath>
#include <limits>
#include <numeric>
#include <string_view>

#include "config/text.hpp"
#include "dynamics/dead_reckoning.hpp"
#include "dynamics/orientation.hpp"
#include "dynamics/units.hpp"

namespace disnode::node {

namespace {

Json id_json(const pdu::EntityId& id) {
  return {{"site", id.site}, {"application", id.application}, {"entity", id.entity}};
}

Json ned_json(const Eigen::Vector3d& ned_m) {
  return {ned_m.x(), ned_m.y(), ned_m.z()};
}

// a count of weapons left, or null when none are carried
Json left_json(const std::optional<int>& left) {
  return left ? Json(*left) : Json(nullptr);
}

Json controls_json(const dyn::Controls& c) {
  return {{"elevator", c.elevator},
          {"aileron", c.aileron},
          {"rudder", c.rudder},
          {"throttle", c.throttle}};
}

// whether `text` holds `part`, ASCII case ignored
bool holds(std::string_view text, std::string_view part) {
  for (std::size_t at = 0; at + part.size() <= text.size(); ++at) {
    if (config::equals_ignoring_case(text.substr(at, part.size()), part)) return true;
  }
  return false;
}

// little-endian bytes of an unsigned integer of `bytes` bytes at out
void put(std::string& out, std::uint64_t value, std::size_t bytes) {
  for (std::size_t b = 0; b < bytes; ++b)
    out.push_back(static_cast<char>((value >> (8 * b)) & 0xff));
}

}  // namespace

double heading_0_360_deg(double psi_rad) {
  const double deg = std::fmod(psi_rad * kDegPerRad, 360.0);
  return deg < 0 ? deg + 360.0 : deg;
}

Json explosions_json(const SeatSnapshot& world) {
  Json list = Json::array();
  for (const render::ExplosionSnapshot& x : world.scene.explosions) {
    list.push_back({{"position_ned_m", ned_json(x.position_ned_m)},
                    {"age_s", x.age_s},
                    {"radius_m", x.radius_m}});
  }
  return list;
}

std::vector<std::size_t> all_entities(const SeatSnapshot& world) {
  std::vector<std::size_t> all(world.facts.size());
  std::iota(all.begin(), all.end(), std::size_t{0});
  return all;
}

Eigen::Vector3d first_aircraft_ned_m(const SeatSnapshot& world) {
  for (std::size_t k = 0; k < world.facts.size(); ++k) {
    if (world.facts[k].aircraft) return world.scene.entities[k].position_ned_m;
  }
  return Eigen::Vector3d::Zero();
}

std::vector<std::size_t> nearest(const SeatSnapshot& world, std::vector<std::size_t> indices,
                                 const Eigen::Vector3d& point_ned_m, std::size_t count) {
  const std::vector<render::EntitySnapshot>& entities = world.scene.entities;
  const auto nearer = [&](std::size_t a, std::size_t b) {
    const double da = (entities[a].position_ned_m - point_ned_m).squaredNorm();
    const double db = (entities[b].position_ned_m - point_ned_m).squaredNorm();
    return da != db ? da < db : a < b;
  };
  const auto room = static_cast<std::ptrdiff_t>(std::min(count, indices.size()));
  std::partial_sort(indices.begin(), indices.begin() + room, indices.end(), nearer);
  indices.resize(static_cast<std::size_t>(room));
  return indices;
}

std::vector<std::size_t> entities_shown(const SeatSnapshot& world,
                                        const std::vector<std::uint64_t>& selected,
                                        std::size_t limit) {
  const std::vector<render::EntitySnapshot>& entities = world.scene.entities;
  assert(entities.size() == world.facts.size());
  std::vector<std::size_t> shown;
  std::vector<std::size_t> rest;

  // local aircraft and the selected entities first
  const auto chosen = [&](std::size_t k) {
    return world.facts[k].local ||
           std::find(selected.begin(), selected.end(), entities[k].id) != selected.end();
  };
  for (std::size_t k = 0; k < entities.size(); ++k) (chosen(k) ? shown : rest).push_back(k);
  if (shown.size() >= limit) {
    shown.resize(limit);
    return shown;
  }

  // then the nearest of the others, as many as there is room for
  const std::vector<std::size_t> near =
      nearest(world, std::move(rest), first_aircraft_ned_m(world), limit - shown.size());
  shown.insert(shown.end(), near.begin(), near.end());
  return shown;
}

double detail_radius_m(const SeatSnapshot& world, const std::vector<std::size_t>& shown,
                       std::size_t limit) {
  // nearest first after the chosen ones: the last is the farthest needed
  constexpr double kMargin = 1.25;
  if (shown.size() < limit || shown.empty()) return std::numeric_limits<double>::infinity();
  const Eigen::Vector3d& last = world.scene.entities[shown.back()].position_ned_m;
  return kMargin * (last - first_aircraft_ned_m(world)).norm();
}

std::vector<std::size_t> entities_listed(const SeatSnapshot& world, const EntityQuery& query) {
  assert(world.whole);
  std::vector<std::size_t> list = all_entities(world);
  if (query.search) {
    std::erase_if(list, [&](std::size_t k) {
      const EntityFacts& f = world.facts[k];
      return !holds(f.marking.text(), *query.search) && !holds(pdu::to_string(f.id), *query.search);
    });
  }
  if (query.near) {
    list = nearest(world, std::move(list), query.at.value_or(first_aircraft_ned_m(world)),
                   *query.near);
  }
  list.erase(list.begin(),
             list.begin() + static_cast<std::ptrdiff_t>(std::min(query.offset, list.size())));
  list.resize(std::min(query.limit, list.size()));
  return list;
}

std::string map_bytes(const SeatSnapshot& world) {
  const std::vector<EntityPlace>& places = world.places;
  std::string out;
  out.reserve(kMapHeaderBytes + kMapBytesPerEntity * places.size());
  out += "DMAP";
  put(out, places.size(), 4);
  put(out, std::bit_cast<std::uint64_t>(world.unix_s), 8);
  // columns: the widest first, so that each starts aligned to its width
  for (float EntityPlace::*axis :
       {&EntityPlace::north_m, &EntityPlace::east_m, &EntityPlace::down_m}) {
    for (const EntityPlace& p : places) put(out, std::bit_cast<std::uint32_t>(p.*axis), 4);
  }
  for (std::uint16_t pdu::EntityId::*part :
       {&pdu::EntityId::site, &pdu::EntityId::application, &pdu::EntityId::entity}) {
    for (const EntityPlace& p : places) put(out, p.id.*part, 2);
  }
  for (const EntityPlace& p : places) put(out, p.force_id, 1);
  for (const EntityPlace& p : places) {
    put(out, (p.local ? kMapLocal : 0) | (p.missile ? kMapMissile : 0), 1);
  }
  return out;
}

Json entities_json(const SeatSnapshot& world, const dyn::TangentPlane& plane,
                   const std::vector<std::size_t>& indices) {
  Json list = Json::array();
  for (const std::size_t k : indices) {
    const render::EntitySnapshot& s = world.scene.entities[k];
    const EntityFacts& f = world.facts[k];
    const dyn::Geodetic g = dyn::ecef_to_geodetic(plane.ecef_from_ned(s.position_ned_m));
    const dyn::EulerAngles a = dyn::euler_from_quaternion(s.attitude_body_to_ned);
    Json e = {{"id", id_json(f.id)},
              {"marking", json_bytes(f.marking.text())},
              {"entity_type", pdu::to_string(f.entity_type)},
              {"force", s.force_id},
              {"local", f.local},
              {"piloted", f.piloted},
              {"position_ned_m", ned_json(s.position_ned_m)},
              {"latitude_deg", g.latitude_rad * kDegPerRad},
              {"longitude_deg", g.longitude_rad * kDegPerRad},
              {"height_m", g.altitude_m},
              {"heading_deg", heading_0_360_deg(a.psi_rad)},
              {"pitch_deg", a.theta_rad * kDegPerRad},
              {"roll_deg", a.phi_rad * kDegPerRad},
              {"speed_mps", f.speed_mps},
              {"dr_algorithm", dyn::to_string(static_cast<dyn::DrAlgorithm>(f.dr_algorithm))},
              {"pdus", f.pdus},
              {"seconds_since_heard", world.unix_s - f.last_heard_unix_s},
              {"damage", s.damage},
              {"missile", s.shape == render::Shape::missile}};
    if (f.controls && f.trim) {
      e["controls"] = controls_json(*f.controls);
      e["trim"] = controls_json(*f.trim);
      e["live"] = f.live;
    }
    // the HUD's aircraft (the first piloted one): the weapons it has left
    if (world.scene.camera.piloted_id == s.id) {
      e["rounds_left"] = left_json(world.scene.hud.gun_rounds);
      e["missiles_left"] = left_json(world.scene.hud.missiles);
    }
    list.push_back(std::move(e));
  }
  return list;
}

}  // namespace disnode::node
