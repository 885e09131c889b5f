// disnode.EntityState and its parts, encode, decode, dead_reckon and read_pcap: the program's DIS
// codec (pdu/entity_state.hpp) and dead reckoning (dynamics/dead_reckoning.hpp,
// node/dis_mapping.hpp).

#include <pybind11/eigen.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include <algorithm>
#include <array>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "dis/dis_mapping.hpp"
#include "dynamics/dead_reckoning.hpp"
#include "dynamics/geodesy.hpp"
#include "node/net/pcap.hpp"
#include "pdu/entity_state.hpp"
#include "pdu/entity_type.hpp"
#include "pdu/timestamp.hpp"
#include "python/bindings.hpp"

namespace disnode::python {
namespace {

namespace py = pybind11;
using py::literals::operator""_a;

// A fixed-size array member as a read-only NumPy array, set from any sequence of its length
// (read-only, so that pdu.location_ecef_m[0] = x fails instead of changing a copy).
template <class C, class T, std::size_t N>
void def_array(py::class_<C>& c, const char* name, std::array<T, N> C::*member, const char* doc) {
  c.def_property(
      name, [member](const C& self) { return read_only_array((self.*member).data(), N); },
      [member](C& self, const std::array<T, N>& value) { self.*member = value; }, doc);
}

// the bytes of a bytes-like object (bytes, bytearray, memoryview of bytes)
std::span<const std::byte> bytes_of(const py::buffer& data, py::buffer_info& info) {
  info = data.request();
  if (info.itemsize != 1 || info.ndim != 1 || info.strides[0] != 1) {
    throw py::type_error("expected a bytes-like object of contiguous bytes");
  }
  return {static_cast<const std::byte*>(info.ptr), static_cast<std::size_t>(info.size)};
}

void add_types(py::module_& m) {
  py::class_<pdu::EntityType>(m, "EntityType",
                              "DIS entity type kind.domain.country.category.subcategory."
                              "specific.extra (SISO-REF-010).")
      .def(py::init<>())
      .def(py::init([](const std::string& text) {
             const std::optional<pdu::EntityType> type = pdu::parse_entity_type(text);
             if (!type) {
               throw InputError("entity type " + config::in_quotes(text) +
                                ": expected six or seven dotted numbers, 1.2.225.2.1.0");
             }
             return *type;
           }),
           "text"_a)
      .def_readwrite("kind", &pdu::EntityType::kind)
      .def_readwrite("domain", &pdu::EntityType::domain)
      .def_readwrite("country", &pdu::EntityType::country)
      .def_readwrite("category", &pdu::EntityType::category)
      .def_readwrite("subcategory", &pdu::EntityType::subcategory)
      .def_readwrite("specific", &pdu::EntityType::specific)
      .def_readwrite("extra", &pdu::EntityType::extra)
      .def(
          "__eq__", [](const pdu::EntityType& a, const pdu::EntityType& b) { return a == b; },
          py::is_operator())
      .def("__str__", [](const pdu::EntityType& t) { return pdu::to_string(t); })
      .def("__repr__",
           [](const pdu::EntityType& t) { return "EntityType('" + pdu::to_string(t) + "')"; });

  py::class_<pdu::PduHeader>(m, "PduHeader", "The 12-byte header of every PDU.")
      .def(py::init<>())
      .def_property(
          "protocol_version",
          [](const pdu::PduHeader& h) { return static_cast<int>(h.protocol_version); },
          [](pdu::PduHeader& h, int version) {
            if (version != 6 && version != 7) {
              throw InputError("protocol_version: expected 6 or 7, got " + std::to_string(version));
            }
            h.protocol_version = static_cast<pdu::ProtocolVersion>(version);
          },
          "6 (IEEE 1278.1a-1998) or 7 (1278.1-2012)")
      .def_readwrite("exercise_id", &pdu::PduHeader::exercise_id)
      .def_readwrite("pdu_type", &pdu::PduHeader::pdu_type)
      .def_readwrite("protocol_family", &pdu::PduHeader::protocol_family)
      .def_readwrite("timestamp", &pdu::PduHeader::timestamp,
                     "raw DIS timestamp: 31 bits of 3600/2^31 s past the hour, low bit 1 absolute")
      .def_readwrite("length", &pdu::PduHeader::length, "as decoded; encode writes the true one")
      .def_readwrite("pdu_status", &pdu::PduHeader::pdu_status, "version 7 only")
      .def_property_readonly(
          "timestamp_s",
          [](const pdu::PduHeader& h) { return pdu::timestamp_seconds(h.timestamp); },
          "Seconds past the hour the timestamp stands for.");

  py::class_<pdu::EntityId>(m, "EntityId", "Site, application, entity.")
      .def(py::init([](std::uint16_t site, std::uint16_t application, std::uint16_t entity) {
             return pdu::EntityId{site, application, entity};
           }),
           "site"_a = 0, "application"_a = 0, "entity"_a = 0)
      .def_readwrite("site", &pdu::EntityId::site)
      .def_readwrite("application", &pdu::EntityId::application)
      .def_readwrite("entity", &pdu::EntityId::entity)
      .def(
          "__eq__", [](const pdu::EntityId& a, const pdu::EntityId& b) { return a == b; },
          py::is_operator())
      .def("__repr__", [](const pdu::EntityId& id) {
        return "EntityId(" + std::to_string(id.site) + ", " + std::to_string(id.application) +
               ", " + std::to_string(id.entity) + ")";
      });

  py::class_<pdu::DeadReckoning> dr(m, "DeadReckoningParameters",
                                    "Dead-reckoning parameters: algorithm 1..9, the 15 other "
                                    "parameter bytes, acceleration (the algorithm's frame, "
                                    "m/s^2) and body angular velocity (rad/s).");
  dr.def(py::init<>())
      .def_readwrite("algorithm", &pdu::DeadReckoning::algorithm)
      .def_property(
          "other_parameters",
          [](const pdu::DeadReckoning& d) {
            return py::bytes(reinterpret_cast<const char*>(d.other_parameters.data()),
                             d.other_parameters.size());
          },
          [](pdu::DeadReckoning& d, const py::bytes& value) {
            const std::string text = value;
            if (text.size() != d.other_parameters.size()) {
              throw InputError("other_parameters: expected 15 bytes, got " +
                               std::to_string(text.size()));
            }
            for (std::size_t k = 0; k < text.size(); ++k) {
              d.other_parameters[k] = static_cast<std::uint8_t>(text[k]);
            }
          });
  def_array(dr, "linear_acceleration_mps2", &pdu::DeadReckoning::linear_acceleration_mps2,
            "float32 x3");
  def_array(dr, "angular_velocity_body_rps", &pdu::DeadReckoning::angular_velocity_body_rps,
            "float32 x3, about the body axes");

  py::class_<pdu::Marking>(m, "Marking", "Character set and up to 11 characters.")
      .def(py::init<>())
      .def_readwrite("character_set", &pdu::Marking::character_set, "1 = ASCII")
      .def_property(
          "text", [](const pdu::Marking& k) { return std::string(k.text()); },
          [](pdu::Marking& k, const std::string& text) {
            if (!k.assign(text)) {
              throw InputError("marking " + config::in_quotes(text) +
                               ": expected at most 11 characters");
            }
          });

  py::class_<pdu::ParameterRecord>(m, "ParameterRecord",
                                   "One 16-byte articulation (v6) or variable (v7) parameter "
                                   "record.")
      .def(py::init<>())
      .def_readwrite("record_type", &pdu::ParameterRecord::record_type,
                     "0 articulated part, 1 attached part")
      .def_readwrite("change", &pdu::ParameterRecord::change)
      .def_readwrite("attached_to", &pdu::ParameterRecord::attached_to)
      .def_readwrite("parameter_type", &pdu::ParameterRecord::parameter_type)
      .def_readwrite("value", &pdu::ParameterRecord::value, "every record type but 1")
      .def_readwrite("attached_type", &pdu::ParameterRecord::attached_type, "record type 1")
      .def(
          "__eq__",
          [](const pdu::ParameterRecord& a, const pdu::ParameterRecord& b) { return a == b; },
          py::is_operator());

  py::class_<pdu::EntityState> es(m, "EntityState",
                                  "Every field of one Entity State PDU. Velocity and location "
                                  "in ECEF axes; orientation psi, theta, phi: successive Z, Y, X "
                                  "rotations of the ECEF axes (rad); see docs/wire-format.md.");
  es.def(py::init<>())
      .def_readwrite("header", &pdu::EntityState::header)
      .def_readwrite("entity_id", &pdu::EntityState::entity_id)
      .def_readwrite("force_id", &pdu::EntityState::force_id,
                     "0 other, 1 friendly, 2 opposing, 3 neutral")
      .def_readwrite("entity_type", &pdu::EntityState::entity_type)
      .def_readwrite("alternative_entity_type", &pdu::EntityState::alternative_entity_type)
      .def_readwrite("appearance", &pdu::EntityState::appearance)
      .def_readwrite("dead_reckoning", &pdu::EntityState::dead_reckoning)
      .def_readwrite("marking", &pdu::EntityState::marking)
      .def_readwrite("capabilities", &pdu::EntityState::capabilities)
      .def_property(
          "parameters", [](const pdu::EntityState& s) { return s.parameters; },
          [](pdu::EntityState& s, const std::vector<pdu::ParameterRecord>& records) {
            s.parameters = records;
          },
          "A list (a copy): assign a new list to change it; at most 255.")
      .def(
          "__eq__", [](const pdu::EntityState& a, const pdu::EntityState& b) { return a == b; },
          py::is_operator());
  def_array(es, "linear_velocity_ecef_mps", &pdu::EntityState::linear_velocity_ecef_mps,
            "float32 x3, ECEF axes");
  def_array(es, "location_ecef_m", &pdu::EntityState::location_ecef_m, "float64 x3, ECEF");
  def_array(es, "orientation_rad", &pdu::EntityState::orientation_rad,
            "float32 psi, theta, phi relative to the ECEF axes");
}

void add_codec(py::module_& m) {
  m.def(
      "encode",
      [](const pdu::EntityState& pdu) {
        std::array<std::byte, pdu::kMaxEntityStateSize> buffer;
        const std::size_t size = pdu::encode_entity_state(pdu, buffer);
        if (size == 0) {
          throw InputError(
              "cannot encode this entity state pdu: " + std::to_string(pdu.parameters.size()) +
              " parameter records (at most 255)");
        }
        return py::bytes(reinterpret_cast<const char*>(buffer.data()), size);
      },
      "pdu"_a,
      "The PDU on the wire (bytes, big-endian) in its header's protocol version, with PDU type "
      "1, family 1 and the true length.");

  m.def(
      "decode",
      [](const py::buffer& data) {
        py::buffer_info info;
        const std::span<const std::byte> datagram = bytes_of(data, info);
        pdu::EntityState pdu;
        const pdu::DecodeResult result = pdu::decode_entity_state(datagram, pdu);
        if (result.status == pdu::DecodeStatus::other_pdu_type) {
          throw DecodeError("not an entity state pdu: pdu type " +
                            std::to_string(pdu.header.pdu_type));
        }
        if (result.status != pdu::DecodeStatus::ok) {
          throw DecodeError(std::string(pdu::to_string(result.status)) + " (byte " +
                            std::to_string(result.offset) + ")");
        }
        return pdu;
      },
      "data"_a,
      "The Entity State PDU one datagram holds (bytes-like); raises DecodeError (an InputError) "
      "with the reason and the byte offset, as `disnode inspect` shows a malformed one.");
}

void add_dead_reckoning(py::module_& m) {
  py::class_<dyn::DrPose>(m, "DeadReckonedPose", "A dead-reckoned location and orientation (ECEF).")
      .def_readonly("location_ecef_m", &dyn::DrPose::location_ecef_m)
      .def_property_readonly(
          "orientation",
          [](const dyn::DrPose& p) {
            const Eigen::Quaterniond& q = p.orientation;
            const std::array<double, 4> wxyz{q.w(), q.x(), q.y(), q.z()};
            return read_only_array(wxyz.data(), wxyz.size());
          },
          "Body-to-ECEF quaternion, scalar first.")
      .def_property_readonly(
          "orientation_rad",
          [](const dyn::DrPose& p) {
            const dyn::EulerAngles e = dyn::dis_angles_from_orientation(p.orientation);
            const std::array<double, 3> angles{e.psi_rad, e.theta_rad, e.phi_rad};
            return read_only_array(angles.data(), angles.size());
          },
          "DIS psi, theta, phi relative to the ECEF axes.");

  m.def(
      "dead_reckon",
      [](const pdu::EntityState& pdu, double dt_s) {
        return dyn::dead_reckon(dis::read_kinematics(pdu), dt_s);
      },
      "pdu"_a, "dt_s"_a,
      "Where the PDU's entity is dt_s seconds after the PDU's time by its dead-reckoning "
      "algorithm (exact, in double; an algorithm outside 1..9 is Static), as the node draws a "
      "remote entity.");
}

// The Entity State PDUs of a capture, field by field: what read_pcap returns.
struct CaptureColumns {
  std::vector<double> t_s, timestamp_s, location, velocity, orientation;
  std::vector<std::int64_t> protocol_version, exercise_id, site, application, entity, force_id,
      dr_algorithm, appearance;
  std::vector<std::string> source, entity_type, marking;
  std::size_t other_pdus = 0, malformed = 0;
  std::string first_malformed;  // "record N: reason"

  std::size_t rows() const { return t_s.size(); }
  void add(const node::PcapRecord& record, const pdu::EntityState& pdu) {
    t_s.push_back(record.time_s);
    timestamp_s.push_back(pdu::timestamp_seconds(pdu.header.timestamp));
    location.insert(location.end(), pdu.location_ecef_m.begin(), pdu.location_ecef_m.end());
    velocity.insert(velocity.end(), pdu.linear_velocity_ecef_mps.begin(),
                    pdu.linear_velocity_ecef_mps.end());
    orientation.insert(orientation.end(), pdu.orientation_rad.begin(), pdu.orientation_rad.end());
    protocol_version.push_back(static_cast<std::int64_t>(pdu.header.protocol_version));
    exercise_id.push_back(pdu.header.exercise_id);
    site.push_back(pdu.entity_id.site);
    application.push_back(pdu.entity_id.application);
    entity.push_back(pdu.entity_id.entity);
    force_id.push_back(pdu.force_id);
    dr_algorithm.push_back(pdu.dead_reckoning.algorithm);
    appearance.push_back(pdu.appearance);
    source.push_back(node::to_string(record.source));
    entity_type.push_back(pdu::to_string(pdu.entity_type));
    marking.push_back(std::string(pdu.marking.text()));
  }
};

// what one row of read_pcap's columns takes at most: nine float64, eight int64 and three
// strings of at most 32, 21 and 11 characters (NumPy: 4 bytes each)
constexpr std::size_t kCaptureRowBytes = 9 * 8 + 8 * 8 + (32 + 21 + 11) * 4;

py::array_t<double> rows_of_three(const std::vector<double>& values) {
  py::array_t<double> out({static_cast<py::ssize_t>(values.size() / 3), py::ssize_t{3}});
  std::copy(values.begin(), values.end(), out.mutable_data());
  return out;
}

py::dict read_pcap(const std::filesystem::path& path) {
  CaptureColumns c;
  {
    py::gil_scoped_release unlocked;
    node::PcapReader reader(path);
    node::PcapRecord record;
    pdu::EntityState pdu;
    for (std::size_t k = 1; reader.next(record); ++k) {
      const pdu::DecodeResult result = pdu::decode_entity_state(record.payload, pdu);
      if (result.status == pdu::DecodeStatus::other_pdu_type) {
        ++c.other_pdus;
      } else if (result.status != pdu::DecodeStatus::ok) {
        if (c.malformed++ == 0) {
          c.first_malformed = "record " + std::to_string(k) + ": " +
                              std::string(pdu::to_string(result.status)) + " (byte " +
                              std::to_string(result.offset) + ")";
        }
      } else {
        if ((c.rows() + 1) * kCaptureRowBytes > kMaxResultBytes) {
          throw InputError(
              path.string() + ": " +
              result_too_large(c.rows() + 1, 20,
                               static_cast<double>((c.rows() + 1) * kCaptureRowBytes)) +
              " (and the capture holds more)");
        }
        c.add(record, pdu);
      }
    }
  }
  if (c.malformed > 0) {
    const std::string warning = path.string() + ": " + std::to_string(c.malformed) +
                                " malformed entity state pdus left out, the first " +
                                c.first_malformed;
    if (PyErr_WarnEx(PyExc_RuntimeWarning, warning.c_str(), 1) != 0) throw py::error_already_set();
  }

  const py::object array = py::module_::import("numpy").attr("array");
  py::dict out;
  out["t"] = py::array_t<double>(static_cast<py::ssize_t>(c.rows()), c.t_s.data());
  out["source"] = array(c.source, "dtype"_a = "str");
  for (auto [name, column] : {std::pair{"protocol_version", &c.protocol_version},
                              std::pair{"exercise_id", &c.exercise_id}}) {
    out[name] = py::array_t<std::int64_t>(static_cast<py::ssize_t>(c.rows()), column->data());
  }
  out["timestamp_s"] =
      py::array_t<double>(static_cast<py::ssize_t>(c.rows()), c.timestamp_s.data());
  for (auto [name, column] : {std::pair{"site", &c.site}, std::pair{"application", &c.application},
                              std::pair{"entity", &c.entity}, std::pair{"force_id", &c.force_id}}) {
    out[name] = py::array_t<std::int64_t>(static_cast<py::ssize_t>(c.rows()), column->data());
  }
  out["entity_type"] = array(c.entity_type, "dtype"_a = "str");
  out["marking"] = array(c.marking, "dtype"_a = "str");
  out["location_ecef_m"] = rows_of_three(c.location);
  out["linear_velocity_ecef_mps"] = rows_of_three(c.velocity);
  out["orientation_rad"] = rows_of_three(c.orientation);
  out["dr_algorithm"] =
      py::array_t<std::int64_t>(static_cast<py::ssize_t>(c.rows()), c.dr_algorithm.data());
  out["appearance"] =
      py::array_t<std::int64_t>(static_cast<py::ssize_t>(c.rows()), c.appearance.data());
  return out;
}

void add_capture(py::module_& m) {
  m.def("read_pcap", &read_pcap, "path"_a,
        "The Entity State PDUs of a capture (pcap or pcapng, as `disnode replay` reads it), as "
        "a dict of NumPy arrays, one element per PDU in capture order: t (the record's time, "
        "s), source ('a.b.c.d:port'), protocol_version, exercise_id, timestamp_s (seconds past "
        "the hour), site, application, entity, force_id, entity_type ('1.2.225.1.5.3.0'), "
        "marking, location_ecef_m, linear_velocity_ecef_mps and orientation_rad (n x 3), "
        "dr_algorithm, appearance. Other PDU types are left out; malformed Entity State PDUs "
        "too, with a RuntimeWarning that counts them. InputError if the file is no capture, or "
        "if the arrays would pass 1 GiB.");
}

}  // namespace

void add_pdu(py::module_& m) {
  add_types(m);
  add_codec(m);
  add_dead_reckoning(m);
  add_capture(m);
}

}  // namespace disnode::python
