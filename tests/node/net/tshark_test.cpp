// Wireshark's DIS dissector as an independent decoder: Entity State PDUs of both versions are
// written with PcapWriter, read back by tshark, and every field it prints must be what was sent.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include "node/net/pcap.hpp"
#include "pdu/entity_state.hpp"
#include "pdu/timestamp.hpp"
#include "tshark.hpp"

namespace disnode::node {
namespace {

using namespace tshark_testing;
using pdu::EntityState;
using pdu::ParameterRecord;
using pdu::ProtocolVersion;

constexpr double kFrameTimeTolS = 1e-6;

// PDUs of both versions with 0, 1 and 3 parameter records; every field differs between them
std::vector<EntityState> test_pdus() {
  std::vector<EntityState> pdus;
  for (ProtocolVersion version : {ProtocolVersion::v6, ProtocolVersion::v7}) {
    for (std::size_t records : {0u, 1u, 3u}) {
      const auto k = static_cast<std::uint8_t>(pdus.size() + 1);
      const float f = static_cast<float>(k);
      EntityState p;
      p.header.protocol_version = version;
      p.header.exercise_id = static_cast<std::uint8_t>(10 + k);
      p.header.timestamp =
          pdu::encode_timestamp(100.0 * k + 0.123, k % 2 != 0 ? pdu::TimeReference::absolute
                                                              : pdu::TimeReference::relative);
      p.header.pdu_status =
          version == ProtocolVersion::v7 ? static_cast<std::uint8_t>(0x40 + k) : 0;
      p.entity_id = {static_cast<std::uint16_t>(1000 + k), static_cast<std::uint16_t>(3101 + k),
                     static_cast<std::uint16_t>(k)};
      p.force_id = static_cast<std::uint8_t>(k % 4);
      p.entity_type = {
          1, 2, static_cast<std::uint16_t>(225 + k), 2, k, static_cast<std::uint8_t>(k + 1), 3};
      p.alternative_entity_type = {3, 1, static_cast<std::uint16_t>(200 + k), 7, 8, k, 9};
      p.linear_velocity_ecef_mps = {120.25F + f, -33.5F * f, 7.125F};
      p.location_ecef_m = {-2707135.985 + k, -4353750.737, 3781611.558 - 0.5 * k};
      p.orientation_rad = {0.3295F, -1.0094F + 0.125F * f, -2.5124F};
      p.appearance = 0x89ABCD00u + k;
      p.dead_reckoning.algorithm = static_cast<std::uint8_t>(1 + k);
      for (std::size_t i = 0; i < 15; ++i) {
        p.dead_reckoning.other_parameters[i] = static_cast<std::uint8_t>(k * 16 + i);
      }
      p.dead_reckoning.linear_acceleration_mps2 = {0.5F * f, 1.25F, -9.75F};
      p.dead_reckoning.angular_velocity_body_rps = {0.05F, 0.1F * f, -0.3F};
      p.marking.assign("NPS A4 " + std::to_string(k));
      p.capabilities = 0x10000u * k + 5;
      for (std::size_t i = 0; i < records; ++i) {
        ParameterRecord r;
        r.record_type = i == 1 ? pdu::kAttachedPartRecord : 0;
        r.change = static_cast<std::uint8_t>(k + i);
        r.attached_to = static_cast<std::uint16_t>(k * 10 + i);
        r.parameter_type = 4096u + 32u * static_cast<std::uint32_t>(i) + k;
        if (r.record_type == pdu::kAttachedPartRecord) {
          r.attached_type = {1, 2, 225, static_cast<std::uint8_t>(4 + i), 6, k, 0};
        } else {
          r.value = 1.25 * k - 0.5 * static_cast<double>(i);
        }
        p.parameters.push_back(r);
      }
      pdus.push_back(p);
    }
  }
  return pdus;
}

double frame_time(std::size_t i) {
  return 1.7e9 + 0.25 * static_cast<double>(i);
}

// writes the PDUs to a pcap, one every 250 ms, UDP from 127.0.0.1:3000 to 239.1.2.3:3000
void write_pcap(const std::filesystem::path& path, const std::vector<EntityState>& pdus) {
  PcapWriter writer(path);
  std::vector<std::byte> buffer(pdu::kMaxEntityStateSize);
  for (std::size_t i = 0; i < pdus.size(); ++i) {
    const std::size_t size = pdu::encode_entity_state(pdus[i], buffer);
    ASSERT_GT(size, 0u);
    writer.write(frame_time(i), kSource, kGroup, {buffer.data(), size});
  }
}

// the fields asked of tshark, in order
const std::vector<std::string> kFields = {
    "frame.time_epoch",
    "ip.src",
    "ip.dst",
    "ip.checksum.status",
    "udp.srcport",
    "udp.dstport",
    "dis.proto_ver",
    "dis.exer_id",
    "dis.pdu_type",
    "dis.proto_fam",
    "dis.timestamp",
    "dis.pdu_length",
    "dis.pdu_status",
    "dis.entity_id_site",
    "dis.entity_id_application",
    "dis.entity_id_entity",
    "dis.force_id",
    "dis.num_articulation_params",
    "dis.entityKind",
    "dis.entityDomain",
    "dis.country",
    "dis.category.air",
    "dis.category",
    "dis.subcategory",
    "dis.specific",
    "dis.extra",
    "dis.entity_linear_velocity.x",
    "dis.entity_linear_velocity.y",
    "dis.entity_linear_velocity.z",
    "dis.entity_location.x",
    "dis.entity_location.y",
    "dis.entity_location.z",
    "dis.entity_orientation.psi",
    "dis.entity_orientation.theta",
    "dis.entity_orientation.phi",
    "dis.appearance",
    "dis.entity_marking_character_set",  // tshark 4.0: the DR algorithm, then the character set
    "dis.dead_reckoning_other_parameters",
    "dis.entity_linear_acceleration.x",
    "dis.entity_linear_acceleration.y",
    "dis.entity_linear_acceleration.z",
    "dis.entity_angular_velocity.x",
    "dis.entity_angular_velocity.y",
    "dis.entity_angular_velocity.z",
    "dis.entity_marking",
    "dis.capabilities",
    "dis.variable_parameter_type",
    "dis.vp.change",
    "dis.vp.attached_indicator",
    "dis.vp.part_attached_to_id",
    "dis.vp.artic_param_type",
    "dis.vp.parameter_value",
    "dis.vp.padding",
};

// one line of tshark output, looked up by field name
class TsharkRow {
 public:
  explicit TsharkRow(std::vector<std::string> values) : values_(std::move(values)) {}
  bool complete() const { return values_.size() == kFields.size(); }
  const std::string& text(const std::string& field) const {
    const auto at = std::find(kFields.begin(), kFields.end(), field);
    return values_.at(static_cast<std::size_t>(at - kFields.begin()));
  }
  // a field that occurs several times (entity types, records) as its comma-separated values
  std::vector<std::string> list(const std::string& field) const {
    return text(field).empty() ? std::vector<std::string>{} : split(text(field), ',');
  }
  double number(const std::string& field) const { return std::stod(text(field)); }

 private:
  std::vector<std::string> values_;
};

template <class T>
std::vector<std::string> strings(const std::vector<T>& values) {
  std::vector<std::string> out;
  for (const T& v : values) out.push_back(std::to_string(v));
  return out;
}

void expect_f32(const TsharkRow& row, const std::string& field, float expected) {
  const double tol = kF32PrintRelTol * std::max(1.0, std::fabs(static_cast<double>(expected)));
  EXPECT_NEAR(row.number(field), expected, tol) << field;
}

void expect_f64(const TsharkRow& row, const std::string& field, double expected) {
  EXPECT_NEAR(row.number(field), expected, kF64PrintRelTol * std::max(1.0, std::fabs(expected)))
      << field;
}

void expect_row_matches(const TsharkRow& row, const EntityState& p, std::size_t index) {
  SCOPED_TRACE("packet " + std::to_string(index + 1));
  const bool v7 = p.header.protocol_version == ProtocolVersion::v7;

  // framing
  EXPECT_NEAR(row.number("frame.time_epoch"), frame_time(index), kFrameTimeTolS);
  EXPECT_EQ(row.text("ip.src"), "127.0.0.1");
  EXPECT_EQ(row.text("ip.dst"), "239.1.2.3");
  EXPECT_EQ(row.text("ip.checksum.status"), "1");  // 1 = good
  EXPECT_EQ(row.text("udp.srcport"), "3000");
  EXPECT_EQ(row.text("udp.dstport"), "3000");

  // header
  EXPECT_EQ(row.text("dis.proto_ver"), v7 ? "7" : "6");
  EXPECT_EQ(row.text("dis.exer_id"), std::to_string(p.header.exercise_id));
  EXPECT_EQ(row.text("dis.pdu_type"), "1");
  EXPECT_EQ(row.text("dis.proto_fam"), "1");
  EXPECT_NEAR(row.number("dis.timestamp"), pdu::timestamp_seconds(p.header.timestamp),
              kTimestampTolS);
  EXPECT_EQ(row.text("dis.pdu_length"), std::to_string(144 + 16 * p.parameters.size()));
  EXPECT_EQ(row.text("dis.pdu_status"), v7 ? hex(p.header.pdu_status, 2) : "");

  // identity; entity types in wire order: the entity's, the alternative, each attached part's
  EXPECT_EQ(row.text("dis.entity_id_site"), std::to_string(p.entity_id.site));
  EXPECT_EQ(row.text("dis.entity_id_application"), std::to_string(p.entity_id.application));
  EXPECT_EQ(row.text("dis.entity_id_entity"), std::to_string(p.entity_id.entity));
  EXPECT_EQ(row.text("dis.force_id"), std::to_string(p.force_id));
  EXPECT_EQ(row.text("dis.num_articulation_params"), std::to_string(p.parameters.size()));
  std::vector<pdu::EntityType> types = {p.entity_type, p.alternative_entity_type};
  for (const ParameterRecord& r : p.parameters) {
    if (r.record_type == pdu::kAttachedPartRecord) types.push_back(r.attached_type);
  }
  std::vector<unsigned> kind, domain, country, air_category, category, subcategory, specific, extra;
  for (const pdu::EntityType& t : types) {
    kind.push_back(t.kind);
    domain.push_back(t.domain);
    country.push_back(t.country);
    (t.kind == 1 && t.domain == 2 ? air_category : category).push_back(t.category);
    subcategory.push_back(t.subcategory);
    specific.push_back(t.specific);
    extra.push_back(t.extra);
  }
  EXPECT_EQ(row.list("dis.entityKind"), strings(kind));
  EXPECT_EQ(row.list("dis.entityDomain"), strings(domain));
  EXPECT_EQ(row.list("dis.country"), strings(country));
  EXPECT_EQ(row.list("dis.category.air"), strings(air_category));
  EXPECT_EQ(row.list("dis.category"), strings(category));
  EXPECT_EQ(row.list("dis.subcategory"), strings(subcategory));
  EXPECT_EQ(row.list("dis.specific"), strings(specific));
  EXPECT_EQ(row.list("dis.extra"), strings(extra));

  // kinematics
  const char* axes[] = {"x", "y", "z"};
  for (std::size_t i = 0; i < 3; ++i) {
    expect_f32(row, std::string("dis.entity_linear_velocity.") + axes[i],
               p.linear_velocity_ecef_mps[i]);
    expect_f64(row, std::string("dis.entity_location.") + axes[i], p.location_ecef_m[i]);
    expect_f32(row, std::string("dis.entity_linear_acceleration.") + axes[i],
               p.dead_reckoning.linear_acceleration_mps2[i]);
    expect_f32(row, std::string("dis.entity_angular_velocity.") + axes[i],
               p.dead_reckoning.angular_velocity_body_rps[i]);
  }
  expect_f32(row, "dis.entity_orientation.psi", p.orientation_rad[0]);
  expect_f32(row, "dis.entity_orientation.theta", p.orientation_rad[1]);
  expect_f32(row, "dis.entity_orientation.phi", p.orientation_rad[2]);
  EXPECT_EQ(row.text("dis.appearance"), hex(p.appearance, 8));

  // dead reckoning, marking, capabilities
  EXPECT_EQ(row.list("dis.entity_marking_character_set"),
            strings(std::vector<unsigned>{p.dead_reckoning.algorithm, p.marking.character_set}));
  std::string other;
  for (std::uint8_t b : p.dead_reckoning.other_parameters) other += hex(b, 2).substr(2);
  EXPECT_EQ(row.text("dis.dead_reckoning_other_parameters"), other);
  EXPECT_EQ(row.text("dis.entity_marking"), std::string(p.marking.text()));
  EXPECT_EQ(row.text("dis.capabilities"), std::to_string(p.capabilities));

  // parameter records
  std::vector<unsigned> record_type, change, attached, attached_to, parameter_type, padding;
  std::vector<float> values;
  for (const ParameterRecord& r : p.parameters) {
    record_type.push_back(r.record_type);
    attached_to.push_back(r.attached_to);
    parameter_type.push_back(r.parameter_type);
    if (r.record_type == pdu::kAttachedPartRecord) {
      attached.push_back(r.change);
    } else {
      change.push_back(r.change);
      const auto [value, pad] = tshark_value(p.header.protocol_version, r.value);
      values.push_back(value);
      padding.push_back(pad);
    }
  }
  EXPECT_EQ(row.list("dis.variable_parameter_type"), strings(record_type));
  EXPECT_EQ(row.list("dis.vp.change"), strings(change));
  EXPECT_EQ(row.list("dis.vp.attached_indicator"), strings(attached));
  EXPECT_EQ(row.list("dis.vp.part_attached_to_id"), strings(attached_to));
  EXPECT_EQ(row.list("dis.vp.artic_param_type"), strings(parameter_type));
  EXPECT_EQ(row.list("dis.vp.padding"), strings(padding));
  const std::vector<std::string> printed = row.list("dis.vp.parameter_value");
  ASSERT_EQ(printed.size(), values.size());
  for (std::size_t i = 0; i < values.size(); ++i) {
    EXPECT_NEAR(std::stod(printed[i]), values[i],
                kF32PrintRelTol * std::max(1.0, std::fabs(static_cast<double>(values[i]))))
        << "record value " << i;
  }
}

class Tshark : public ::testing::Test {
 protected:
  void SetUp() override {
    if (!have_tshark()) GTEST_SKIP() << "tshark is not installed (Debian package tshark)";
    write_pcap(file_, pdus_);
  }
  void TearDown() override { std::filesystem::remove(file_); }

  const std::vector<EntityState> pdus_ = test_pdus();
  const std::filesystem::path file_ = temp_path("pdus.pcap");
};

TEST_F(Tshark, PrintsEveryFieldAsEncoded) {
  const std::vector<std::vector<std::string>> rows = tshark_fields(file_, kFields);
  ASSERT_EQ(rows.size(), pdus_.size());
  for (std::size_t i = 0; i < pdus_.size(); ++i) {
    const TsharkRow row(rows[i]);
    ASSERT_TRUE(row.complete()) << "packet " << i + 1;
    expect_row_matches(row, pdus_[i], i);
  }
}

TEST_F(Tshark, FindsNothingMalformed) {
  EXPECT_EQ(tshark(file_, kProblems), "");
}

TEST_F(Tshark, WouldFindACutPdu) {
  // the check above can fail: an Entity State PDU cut to 100 bytes is flagged
  const std::filesystem::path cut = temp_path("cut.pcap");
  {
    PcapWriter writer(cut);
    std::vector<std::byte> buffer(pdu::kMaxEntityStateSize);
    ASSERT_GT(pdu::encode_entity_state(pdus_[0], buffer), 100u);
    writer.write(0.0, kSource, kGroup, {buffer.data(), 100});
  }
  EXPECT_EQ(tshark(cut, kProblems), "1\n");
  std::filesystem::remove(cut);
}

}  // namespace
}  // namespace disnode::node
