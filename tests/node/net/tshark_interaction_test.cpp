// Wireshark's DIS dissector as an independent decoder of the interaction PDUs: Fire,
// Detonation, Collision and the simulation management PDUs of both versions are written with
// PcapWriter and read back by tshark, and every field it prints of every one must be what was
// sent; no field it was not sent may appear. Munition, warhead and fuse values are
// SISO-REF-010's (v29): 2.1.225.1.1.2 AIM-9D Sidewinder (entity type UID 19409), 2.1.225.2.3.2
// 20 mm PGU-28/B SAPHEI (UID 19511); warhead 1610 "HE, Continuous Rod", 1200 "HE, Incendiary";
// fuse 3700 "Proximity, Infrared", 1000 "Contact".

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <map>
#include <string>
#include <variant>
#include <vector>

#include "node/net/pcap.hpp"
#include "pdu/pdu.hpp"
#include "pdu/timestamp.hpp"
#include "tshark.hpp"

namespace disnode::node {
namespace {

using namespace tshark_testing;
using namespace pdu;

// tshark 4.0 shows a clock time as hour * 3600 s (the hour read unsigned) plus the time past
// the hour computed with 2^31 - 1 units an hour and truncated to milliseconds
constexpr double kClockTimeTolS = 1.001e-3;

// every field tshark prints of these PDUs
const std::vector<std::string> kInteractionFields = {
    "dis.proto_ver", "dis.exer_id", "dis.pdu_type", "dis.proto_fam", "dis.timestamp",
    "dis.pdu_length", "dis.pdu_status",
    // entity IDs in wire order, and the event ID
    "dis.entity_id_site", "dis.entity_id_application", "dis.entity_id_entity", "dis.site",
    "dis.application", "dis.event_number",
    // warfare
    "dis.fire.mission_index", "dis.fire.location.x", "dis.fire.location.y", "dis.fire.location.z",
    "dis.detonation.location.x", "dis.detonation.location.y", "dis.detonation.location.z",
    "dis.entity_location.x", "dis.entity_location.y", "dis.entity_location.z",
    "dis.detonation.result", "dis.range",
    // burst descriptor and attached parts: entity types in wire order
    "dis.entityKind", "dis.entityDomain", "dis.country", "dis.category", "dis.subcategory",
    "dis.specific", "dis.extra", "dis.warhead", "dis.fuse", "dis.quality", "dis.rate",
    // velocities of fire, detonation and collision
    "dis.linear_velocity.x", "dis.linear_velocity.y", "dis.linear_velocity.z",
    // detonation records
    "dis.num_articulation_params", "dis.variable_parameter_type", "dis.vp.change",
    "dis.vp.attached_indicator", "dis.vp.part_attached_to_id", "dis.vp.artic_param_type",
    "dis.vp.parameter_value", "dis.vp.padding",
    // collision
    "dis.collision.type", "dis.collision.mass", "dis.collision.location.x",
    "dis.collision.location.y", "dis.collision.location.z",
    // simulation management
    "dis.clocktime", "dis.reason", "dis.frozen_behavior", "dis.acknowledge_flag",
    "dis.response_flag", "dis.request_id"};

// what one field must show: each occurrence's value, within an absolute tolerance
struct FieldValue {
  double value = 0.0;
  double tolerance = 0.0;
};
using Expected = std::map<std::string, std::vector<FieldValue>>;

void add(Expected& e, const std::string& field, double value, double tolerance = 0.0) {
  e[field].push_back({value, tolerance});
}
void add_f32(Expected& e, const std::string& field, float value) {
  add(e, field, value, kF32PrintRelTol * std::max(1.0, std::fabs(static_cast<double>(value))));
}
void add_f64(Expected& e, const std::string& field, double value) {
  add(e, field, value, kF64PrintRelTol * std::max(1.0, std::fabs(value)));
}
void add_f32s(Expected& e, const std::string& prefix, const Vec3f& v) {
  add_f32(e, prefix + ".x", v[0]);
  add_f32(e, prefix + ".y", v[1]);
  add_f32(e, prefix + ".z", v[2]);
}
void add_f64s(Expected& e, const std::string& prefix, const Vec3d& v) {
  add_f64(e, prefix + ".x", v[0]);
  add_f64(e, prefix + ".y", v[1]);
  add_f64(e, prefix + ".z", v[2]);
}
void add_id(Expected& e, const EntityId& id) {
  add(e, "dis.entity_id_site", id.site);
  add(e, "dis.entity_id_application", id.application);
  add(e, "dis.entity_id_entity", id.entity);
}
void add_event(Expected& e, const EventId& id) {
  add(e, "dis.site", id.site);
  add(e, "dis.application", id.application);
  add(e, "dis.event_number", id.event_number);
}
void add_type(Expected& e, const EntityType& t) {
  add(e, "dis.entityKind", t.kind);
  add(e, "dis.entityDomain", t.domain);
  add(e, "dis.country", t.country);
  add(e, "dis.category", t.category);
  add(e, "dis.subcategory", t.subcategory);
  add(e, "dis.specific", t.specific);
  add(e, "dis.extra", t.extra);
}
void add_burst(Expected& e, const BurstDescriptor& b) {
  add_type(e, b.munition);
  add(e, "dis.warhead", b.warhead);
  add(e, "dis.fuse", b.fuse);
  add(e, "dis.quality", b.quantity);
  add(e, "dis.rate", b.rate_rpm);
}
void add_clock(Expected& e, const ClockTime& t) {
  add(e, "dis.clocktime", t.hour * 3600.0 + timestamp_seconds(t.time_past_hour), kClockTimeTolS);
}

void add_header(Expected& e, const PduHeader& h, std::size_t length) {
  const bool v7 = h.protocol_version == ProtocolVersion::v7;
  add(e, "dis.proto_ver", v7 ? 7 : 6);
  add(e, "dis.exer_id", h.exercise_id);
  add(e, "dis.pdu_type", h.pdu_type);
  add(e, "dis.proto_fam", h.protocol_family);
  add(e, "dis.timestamp", timestamp_seconds(h.timestamp), kTimestampTolS);
  add(e, "dis.pdu_length", static_cast<double>(length));
  if (v7) add(e, "dis.pdu_status", h.pdu_status);
}

// what tshark must print of each PDU
struct ExpectedFields {
  Expected e;
  void operator()(const PduHeader&) {}
  void operator()(const EntityState&) {}
  void operator()(const Fire& p) {
    add_id(e, p.firing_entity_id);
    add_id(e, p.target_entity_id);
    add_id(e, p.munition_id);
    add_event(e, p.event_id);
    add(e, "dis.fire.mission_index", p.fire_mission_index);
    add_f64s(e, "dis.fire.location", p.location_ecef_m);
    add_burst(e, p.burst);
    add_f32s(e, "dis.linear_velocity", p.velocity_ecef_mps);
    add_f32(e, "dis.range", p.range_m);
  }
  void operator()(const Detonation& p) {
    add_id(e, p.firing_entity_id);
    add_id(e, p.target_entity_id);
    add_id(e, p.munition_id);
    add_event(e, p.event_id);
    add_f32s(e, "dis.linear_velocity", p.velocity_ecef_mps);
    add_f64s(e, "dis.detonation.location", p.location_ecef_m);
    add_burst(e, p.burst);
    add_f32s(e, "dis.entity_location", p.location_entity_m);
    add(e, "dis.detonation.result", static_cast<double>(p.result));
    add(e, "dis.num_articulation_params", static_cast<double>(p.parameters.size()));
    for (const ParameterRecord& r : p.parameters) {
      add(e, "dis.variable_parameter_type", r.record_type);
      add(e, "dis.vp.part_attached_to_id", r.attached_to);
      add(e, "dis.vp.artic_param_type", r.parameter_type);
      if (r.record_type == kAttachedPartRecord) {
        add(e, "dis.vp.attached_indicator", r.change);
        add_type(e, r.attached_type);
      } else {
        add(e, "dis.vp.change", r.change);
        const auto [value, padding] = tshark_value(p.header.protocol_version, r.value);
        add_f32(e, "dis.vp.parameter_value", value);
        add(e, "dis.vp.padding", padding);
      }
    }
  }
  void operator()(const Collision& p) {
    add_id(e, p.issuing_entity_id);
    add_id(e, p.colliding_entity_id);
    add_event(e, p.event_id);
    add(e, "dis.collision.type", static_cast<double>(p.collision_type));
    add_f32s(e, "dis.linear_velocity", p.velocity_ecef_mps);
    add_f32(e, "dis.collision.mass", p.mass_kg);
    add_f32s(e, "dis.collision.location", p.location_body_m);
  }
  void operator()(const CreateEntity& p) {
    request(p.originating_id, p.receiving_id, p.request_id);
  }
  void operator()(const RemoveEntity& p) {
    request(p.originating_id, p.receiving_id, p.request_id);
  }
  void operator()(const StartResume& p) {
    add_id(e, p.originating_id);
    add_id(e, p.receiving_id);
    add_clock(e, p.real_world_time);
    add_clock(e, p.simulation_time);
    add(e, "dis.request_id", p.request_id);
  }
  void operator()(const StopFreeze& p) {
    add_id(e, p.originating_id);
    add_id(e, p.receiving_id);
    add_clock(e, p.real_world_time);
    add(e, "dis.reason", static_cast<double>(p.reason));
    add(e, "dis.frozen_behavior", static_cast<double>(p.frozen_behavior));
    add(e, "dis.request_id", p.request_id);
  }
  void operator()(const Acknowledge& p) {
    add_id(e, p.originating_id);
    add_id(e, p.receiving_id);
    add(e, "dis.acknowledge_flag", static_cast<double>(p.acknowledge_flag));
    add(e, "dis.response_flag", static_cast<double>(p.response_flag));
    add(e, "dis.request_id", p.request_id);
  }
  void request(const EntityId& from, const EntityId& to, std::uint32_t id) {
    add_id(e, from);
    add_id(e, to);
    add(e, "dis.request_id", id);
  }
};

// an engagement's PDUs in both versions, every field different from the others'
std::vector<Pdu> interaction_pdus() {
  std::vector<Pdu> pdus;
  const BurstDescriptor missile{
      .munition = {2, 1, 225, 1, 1, 2, 0}, .warhead = 1610, .fuse = 3700, .quantity = 1};
  const BurstDescriptor burst{.munition = {2, 1, 225, 2, 3, 2, 0},
                              .warhead = 1200,
                              .fuse = 1000,
                              .quantity = 50,
                              .rate_rpm = 4000};
  for (ProtocolVersion version : {ProtocolVersion::v6, ProtocolVersion::v7}) {
    const bool v7 = version == ProtocolVersion::v7;
    const auto k = static_cast<std::uint16_t>(v7 ? 2 : 1);
    const float f = static_cast<float>(k);
    PduHeader h{.protocol_version = version,
                .exercise_id = static_cast<std::uint8_t>(20 + k),
                .timestamp = encode_timestamp(100.0 * k + 0.123, TimeReference::absolute),
                .pdu_status = static_cast<std::uint8_t>(v7 ? 0x04 : 0)};
    const auto with_type = [&](PduType type) {
      PduHeader t = h;
      t.pdu_type = static_cast<std::uint8_t>(type);
      t.protocol_family = static_cast<std::uint8_t>(family_of(type));
      return t;
    };
    const EntityId shooter{static_cast<std::uint16_t>(900 + k), 3101, 1};
    const EntityId target{static_cast<std::uint16_t>(800 + k), 3102, 7};
    const EntityId missile_id{shooter.site, 3101, static_cast<std::uint16_t>(40 + k)};
    const EventId event{shooter.site, 3101, static_cast<std::uint16_t>(500 + k)};
    const Vec3d launch{-2707135.985 + k, -4353750.737, 3781611.558 - 0.5 * k};

    Fire fire{.header = with_type(PduType::fire),
              .firing_entity_id = shooter,
              .target_entity_id = target,
              .munition_id = missile_id,
              .event_id = event,
              .fire_mission_index = 70000u + k,
              .location_ecef_m = launch,
              .burst = missile,
              .velocity_ecef_mps = {310.5F * f, -120.25F, 10.125F},
              .range_m = 1850.5F + f};
    pdus.push_back(fire);
    fire.munition_id = kNoEntity;  // a gun burst is no tracked entity
    fire.burst = burst;
    fire.event_id.event_number = static_cast<std::uint16_t>(event.event_number + 10);
    pdus.push_back(fire);

    Detonation hit{.header = with_type(PduType::detonation),
                   .firing_entity_id = shooter,
                   .target_entity_id = target,
                   .munition_id = missile_id,
                   .event_id = event,
                   .velocity_ecef_mps = {280.0F, -101.5F * f, 3.75F},
                   .location_ecef_m = {launch[0] + 1500.25, launch[1] - 700.5, launch[2] + 40},
                   .burst = missile,
                   .location_entity_m = {3.5F, -1.25F * f, 0.5F},
                   .result = DetonationResult::entity_proximate_detonation};
    pdus.push_back(hit);
    hit.result = DetonationResult::none;
    hit.target_entity_id = kNoEntity;
    hit.parameters = {
        {.record_type = 0, .change = 3, .attached_to = 0, .parameter_type = 4107, .value = 0.5 * f},
        {.record_type = kAttachedPartRecord,
         .change = 1,
         .attached_to = 0,
         .parameter_type = 896,
         .attached_type = {2, 1, 225, 1, 1, 2, static_cast<std::uint8_t>(k)}}};
    pdus.push_back(hit);

    pdus.push_back(
        Collision{.header = with_type(PduType::collision),
                  .issuing_entity_id = target,
                  .colliding_entity_id = shooter,
                  .event_id = {target.site, 3102, static_cast<std::uint16_t>(9 + k)},
                  .collision_type = v7 ? CollisionType::elastic : CollisionType::inelastic,
                  .velocity_ecef_mps = {150.25F, -20.5F * f, 1.125F},
                  .mass_kg = 10410.5F * f,
                  .location_body_m = {4.25F, -0.5F, 1.5F * f}});

    const EntityId manager{1, static_cast<std::uint16_t>(3100 + k), 0};
    const ClockTime now{473615 + k, encode_timestamp(1234.5 + k, TimeReference::absolute)};
    pdus.push_back(CreateEntity{.header = with_type(PduType::create_entity),
                                .originating_id = manager,
                                .receiving_id = simulation_address(2, 3102),
                                .request_id = 10u + k});
    pdus.push_back(RemoveEntity{.header = with_type(PduType::remove_entity),
                                .originating_id = manager,
                                .receiving_id = target,
                                .request_id = 20u + k});
    pdus.push_back(
        StartResume{.header = with_type(PduType::start_resume),
                    .originating_id = manager,
                    .receiving_id = kAllEntities,
                    .real_world_time = now,
                    .simulation_time = {k, encode_timestamp(60.25 * k, TimeReference::relative)},
                    .request_id = 30u + k});
    pdus.push_back(StopFreeze{
        .header = with_type(PduType::stop_freeze),
        .originating_id = manager,
        .receiving_id = kAllEntities,
        .real_world_time = now,
        .reason = v7 ? StopFreezeReason::recess : StopFreezeReason::termination,
        .frozen_behavior = v7 ? FrozenBehavior::transmit_updates | FrozenBehavior::process_updates
                              : FrozenBehavior::none,
        .request_id = 40u + k});
    pdus.push_back(Acknowledge{
        .header = with_type(PduType::acknowledge),
        .originating_id = {2, 3102, 0},
        .receiving_id = manager,
        .acknowledge_flag = AcknowledgeFlag::stop_freeze,
        .response_flag = v7 ? ResponseFlag::unable_to_comply : ResponseFlag::able_to_comply,
        .request_id = 40u + k});
  }
  return pdus;
}

class TsharkInteraction : public ::testing::Test {
 protected:
  void SetUp() override {
    if (!have_tshark()) GTEST_SKIP() << "tshark is not installed (Debian package tshark)";
    PcapWriter writer(file_);
    std::vector<std::byte> buffer(kMaxPduSize);
    for (std::size_t i = 0; i < pdus_.size(); ++i) {
      const std::size_t size = encode_pdu(pdus_[i], buffer);
      ASSERT_GT(size, 0u);
      writer.write(1.7e9 + 0.25 * static_cast<double>(i), kSource, kGroup, {buffer.data(), size});
    }
  }
  void TearDown() override { std::filesystem::remove(file_); }

  const std::vector<Pdu> pdus_ = interaction_pdus();
  const std::filesystem::path file_ = temp_path("interaction.pcap");
};

TEST_F(TsharkInteraction, PrintsEveryFieldAsEncodedAndNoOther) {
  const std::vector<std::vector<std::string>> rows = tshark_fields(file_, kInteractionFields);
  ASSERT_EQ(rows.size(), pdus_.size());
  for (std::size_t i = 0; i < pdus_.size(); ++i) {
    SCOPED_TRACE("packet " + std::to_string(i + 1) + ", " +
                 std::string(to_string(static_cast<PduType>(header_of(pdus_[i]).pdu_type))));
    ASSERT_EQ(rows[i].size(), kInteractionFields.size());
    ExpectedFields expected;
    add_header(expected.e, header_of(pdus_[i]), encoded_size(pdus_[i]));
    std::visit(expected, pdus_[i]);
    for (std::size_t f = 0; f < kInteractionFields.size(); ++f) {
      const std::vector<FieldValue>& want = expected.e[kInteractionFields[f]];
      const std::vector<std::string> shown =
          rows[i][f].empty() ? std::vector<std::string>{} : split(rows[i][f], ',');
      ASSERT_EQ(shown.size(), want.size()) << kInteractionFields[f] << ": " << rows[i][f];
      for (std::size_t k = 0; k < want.size(); ++k) {
        EXPECT_NEAR(std::stod(shown[k]), want[k].value, want[k].tolerance)
            << kInteractionFields[f] << " #" << k + 1;
      }
    }
  }
}

TEST_F(TsharkInteraction, FindsNothingMalformed) {
  EXPECT_EQ(tshark(file_, kProblems), "");
}

TEST_F(TsharkInteraction, WouldFindACutPdu) {
  // the check above can fail: a Detonation PDU cut inside its records is flagged
  const std::filesystem::path cut = temp_path("interaction_cut.pcap");
  {
    PcapWriter writer(cut);
    std::vector<std::byte> buffer(kMaxPduSize);
    const std::size_t size = encode_pdu(pdus_[3], buffer);
    ASSERT_GT(size, kDetonationSize + 8);
    writer.write(0.0, kSource, kGroup, {buffer.data(), kDetonationSize + 8});
  }
  EXPECT_EQ(tshark(cut, kProblems), "1\n");
  std::filesystem::remove(cut);
}

}  // namespace
}  // namespace disnode::node
