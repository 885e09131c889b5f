#include "node/web/web_world.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <numeric>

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
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();
  for (std::size_t k = 0; k < entities.size(); ++k) {
    if (world.facts[k].local) {
      centre = entities[k].position_ned_m;
      break;
    }
  }
  const auto nearer = [&](std::size_t a, std::size_t b) {
    const double da = (entities[a].position_ned_m - centre).squaredNorm();
    const double db = (entities[b].position_ned_m - centre).squaredNorm();
    return da != db ? da < db : a < b;
  };
  const std::size_t room = std::min(limit - shown.size(), rest.size());
  std::partial_sort(rest.begin(), rest.begin() + static_cast<std::ptrdiff_t>(room), rest.end(),
                    nearer);
  shown.insert(shown.end(), rest.begin(), rest.begin() + static_cast<std::ptrdiff_t>(room));
  return shown;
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
              {"marking", json_bytes(f.marking)},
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
