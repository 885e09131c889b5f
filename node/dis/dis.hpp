#pragma once
// One entity of your own on a DIS network, and the others' entities back (IEEE 1278.1 Entity
// State PDUs; the DIS world frame is ECEF, WGS-84). The sockets are yours: this library turns
// state into the bytes to send, and received bytes into dead-reckoned entities.
//
//   // state in: NED on a tangent plane (dis::NedState), or ECEF (dyn::EntityTruth) directly
//   const dyn::TangentPlane plane(dyn::Geodetic{.latitude_rad = .., .longitude_rad = ..});
//   const dis::LocalEntity me{.entity_id = {1, 1, 1}, .entity_type = {1, 2, 225, 2, 1},
//                             .marking = "MINE"};
//   dis::Announcer announcer(std::span(&me, 1), {.send_policy = {.position_threshold_m = 1.0}});
//   dyn::SendReason reason{};
//   auto bytes = announcer.update(0, dis::ecef_truth(state, plane, t_s), reason);
//   if (!bytes.empty()) send(bytes);  // PDUs out when the send policy says so
//
//   // PDUs in, dead-reckoned entities out
//   dis::EntityTable table({.frame_step_s = 1.0 / 60});
//   pdu::EntityState pdu;
//   if (pdu::decode_entity_state(received, pdu).status == pdu::DecodeStatus::ok)
//     table.apply(pdu, unix_s, [](const dis::RemoteEntity&) { /* it left */ });
//   table.advance(unix_s, [](const dis::RemoteEntity&) { /* it timed out */ });  // each frame
//   for (const dis::RemoteEntity& e : table.entities()) draw(table.track_of(e).location_ecef_m());
//
// docs/library.md walks through it.

#include "dis/announcer.hpp"
#include "dis/dis_mapping.hpp"
#include "dis/entity_table.hpp"
#include "dynamics/geodesy.hpp"
#include "dynamics/send_policy.hpp"
#include "pdu/entity_state.hpp"
