"""disnode.encode, decode and dead_reckon against the program's own PDUs: every Entity State PDU
of `disnode fly --pdus` decodes, reads as an independent unpacking of the bytes says, and encodes
back to the same bytes; dead reckoning from one PDU lands near where the next one puts the
aircraft, and an FPW entity moves in a straight line."""
import math
import struct

import numpy as np
import pytest

import disnode

POSITION_THRESHOLD_M = 1.0  # the shipped exercises' [network] default (docs/exercise-format.md)


def pcap_payloads(path):
    """The UDP payloads of a pcap of raw IPv4 packets (LINKTYPE_RAW), read with struct alone."""
    data = path.read_bytes()
    magic, _, _, _, _, _, link_type = struct.unpack_from("<IHHiIII", data, 0)
    assert magic == 0xA1B2C3D4 and link_type in (101, 228, 12)
    payloads, offset = [], 24
    while offset < len(data):
        _, _, included, _ = struct.unpack_from("<IIII", data, offset)
        packet = data[offset + 16:offset + 16 + included]
        header_bytes = (packet[0] & 0x0F) * 4
        assert packet[9] == 17  # UDP
        payloads.append(packet[header_bytes + 8:])
        offset += 16 + included
    return payloads


def write_pcap(path, payloads):
    """A pcap of raw IPv4/UDP packets (LINKTYPE_RAW) holding these payloads, written with struct
    alone: 127.0.0.1:3000 to 239.1.2.3:3000, one record a second."""
    records = [struct.pack("<IHHiIII", 0xA1B2C3D4, 2, 4, 0, 0, 65535, 101)]
    for k, payload in enumerate(payloads):
        udp = struct.pack(">HHHH", 3000, 3000, 8 + len(payload), 0) + payload
        ip = struct.pack(">BBHHHBBH4s4s", 0x45, 0, 20 + len(udp), 0, 0, 1, 17, 0,
                         bytes([127, 0, 0, 1]), bytes([239, 1, 2, 3])) + udp
        records.append(struct.pack("<IIII", k, 0, len(ip), len(ip)) + ip)
    path.write_bytes(b"".join(records))
    return path


@pytest.fixture(scope="module")
def flown_pcap(program, tmp_path_factory):
    """The capture of the PDUs the send policy emits over a 60 s flight of the mixed exercise."""
    pcap = tmp_path_factory.mktemp("pdus") / "mixed.pcap"
    program("fly", "config/exercises/mixed.toml", "--duration", 60, "--out", "/dev/null",
            "--pdus", pcap)
    return pcap


@pytest.fixture(scope="module")
def flown_pdus(flown_pcap):
    """The PDUs of flown_pcap, as bytes."""
    payloads = pcap_payloads(flown_pcap)
    assert len(payloads) > 20
    return payloads


def test_program_pdus_decode_and_encode_back(flown_pdus):
    for payload in flown_pdus:
        pdu = disnode.decode(payload)
        assert disnode.encode(pdu) == payload

        # the fields an unpacking of the bytes reads (docs/wire-format.md)
        version, exercise, kind, family, timestamp, length = struct.unpack_from(">BBBBIH",
                                                                                payload, 0)
        assert (pdu.header.protocol_version, pdu.header.exercise_id, pdu.header.pdu_type,
                pdu.header.protocol_family, pdu.header.timestamp, pdu.header.length) == (
                    version, exercise, kind, family, timestamp, length)
        site, application, entity = struct.unpack_from(">HHH", payload, 12)
        assert pdu.entity_id == disnode.EntityId(site, application, entity)
        assert tuple(pdu.linear_velocity_ecef_mps) == struct.unpack_from(">3f", payload, 36)
        assert tuple(pdu.location_ecef_m) == struct.unpack_from(">3d", payload, 48)
        assert tuple(pdu.orientation_rad) == struct.unpack_from(">3f", payload, 72)
        assert pdu.dead_reckoning.algorithm == payload[88]
        assert tuple(pdu.dead_reckoning.angular_velocity_body_rps) == struct.unpack_from(
            ">3f", payload, 116)
        assert pdu.marking.text == payload[129:140].rstrip(b"\0").decode()
        kind, domain, country = struct.unpack_from(">BBH", payload, 20)
        assert (pdu.entity_type.kind, pdu.entity_type.domain, pdu.entity_type.country) == (
            kind, domain, country)


def test_a_changed_field_is_encoded_where_the_standard_puts_it(flown_pdus):
    pdu = disnode.decode(flown_pdus[0])
    pdu.location_ecef_m = (1.0, -2.5, 6.4e6)
    pdu.entity_id.entity = 4242
    pdu.marking.text = "PY"
    pdu.header.protocol_version = 6
    encoded = disnode.encode(pdu)
    assert struct.unpack_from(">3d", encoded, 48) == (1.0, -2.5, 6.4e6)
    assert struct.unpack_from(">H", encoded, 16) == (4242,)
    assert encoded[129:140] == b"PY" + b"\0" * 9
    assert encoded[0] == 6
    assert disnode.decode(encoded) == pdu


def test_malformed_datagrams_raise_with_the_reason(flown_pdus):
    with pytest.raises(disnode.DecodeError, match=r"shorter than the 12-byte header \(byte 5\)"):
        disnode.decode(b"\x07" * 5)
    with pytest.raises(disnode.DecodeError, match="length field disagrees"):
        disnode.decode(flown_pdus[0] + bytes(16))
    with pytest.raises(disnode.DecodeError, match="not an entity state pdu: pdu type 2"):
        disnode.decode(bytes([7, 1, 2, 2]) + bytes(140))
    assert issubclass(disnode.DecodeError, disnode.InputError)
    with pytest.raises(disnode.InputError, match="at most 11 characters"):
        disnode.EntityState().marking.text = "TWELVE CHARS"


def test_dead_reckoning_reaches_the_next_pdu(flown_pdus):
    """The sender sends again when its own dead reckoning of the last PDU is off by more than
    the threshold, checked each frame: so the next PDU of an entity lies within the threshold
    of the last one dead-reckoned to its time, plus what the error grows in one frame."""
    last, errors = {}, []
    for payload in flown_pdus:
        pdu = disnode.decode(payload)
        key = (pdu.entity_id.site, pdu.entity_id.application, pdu.entity_id.entity)
        if key in last:
            before = last[key]
            dt_s = pdu.header.timestamp_s - before.header.timestamp_s
            pose = disnode.dead_reckon(before, dt_s)
            errors.append(np.linalg.norm(pose.location_ecef_m - np.array(pdu.location_ecef_m)))
        last[key] = pdu
    assert errors
    assert max(errors) < POSITION_THRESHOLD_M + 0.5


def test_fpw_moves_in_a_straight_line(flown_pdus):
    pdu = disnode.decode(flown_pdus[0])
    pdu.dead_reckoning.algorithm = 2  # FPW: constant velocity, world axes, fixed attitude
    start = disnode.dead_reckon(pdu, 0.0)
    assert np.array_equal(start.location_ecef_m, pdu.location_ecef_m)
    pose = disnode.dead_reckon(pdu, 3.0)
    expected = np.array(pdu.location_ecef_m) + 3.0 * np.array(pdu.linear_velocity_ecef_mps)
    assert np.allclose(pose.location_ecef_m, expected, rtol=0, atol=1e-6)
    # the same angles, each to within float32 rounding (phi near pi may come out as -pi)
    for got, sent in zip(pose.orientation_rad, pdu.orientation_rad):
        assert abs(math.remainder(got - sent, 2 * math.pi)) < 1e-6
    assert math.isclose(np.linalg.norm(pose.orientation), 1.0, abs_tol=1e-12)


def test_read_pcap_gives_every_pdu_of_a_capture_as_columns(flown_pcap, flown_pdus):
    columns = disnode.read_pcap(flown_pcap)
    n = len(flown_pdus)
    assert all(len(array) == n for array in columns.values())
    for k, payload in enumerate(flown_pdus):
        pdu = disnode.decode(payload)
        assert struct.unpack_from(">3d", payload, 48) == tuple(columns["location_ecef_m"][k])
        assert struct.unpack_from(">3f", payload, 36) == tuple(
            columns["linear_velocity_ecef_mps"][k])
        assert struct.unpack_from(">3f", payload, 72) == tuple(columns["orientation_rad"][k])
        assert struct.unpack_from(">HHH", payload, 12) == (
            columns["site"][k], columns["application"][k], columns["entity"][k])
        assert columns["marking"][k] == payload[129:140].rstrip(b"\0").decode()
        assert columns["entity_type"][k] == str(pdu.entity_type)
        assert columns["dr_algorithm"][k] == payload[88]
        assert columns["timestamp_s"][k] == pdu.header.timestamp_s
        assert columns["protocol_version"][k] == payload[0]
    assert columns["location_ecef_m"].dtype == np.float64
    assert columns["site"].dtype == np.int64
    assert np.all(np.diff(columns["t"]) >= 0)


def test_read_pcap_leaves_out_other_pdus_and_counts_malformed_ones(flown_pdus, tmp_path):
    good = flown_pdus[:3]
    other = bytes([7, 1, 2, 2]) + bytes(140)  # a Fire PDU
    short = flown_pdus[3][:100]
    path = write_pcap(tmp_path / "mixed.pcap", [good[0], other, short, good[1], good[2]])
    with pytest.warns(RuntimeWarning, match=r"1 malformed entity state pdus left out, the first "
                                            r"record 3: "):
        columns = disnode.read_pcap(path)
    assert columns["entity"].tolist() == [disnode.decode(p).entity_id.entity for p in good]
    assert columns["source"].tolist() == ["127.0.0.1:3000"] * 3
    assert columns["t"].tolist() == [0.0, 3.0, 4.0]
    with pytest.raises(disnode.InputError, match="none.pcap"):
        disnode.read_pcap(tmp_path / "none.pcap")


def test_every_vector_is_a_read_only_numpy_array(flown_pdus):
    pdu = disnode.decode(flown_pdus[0])
    fleet = disnode.Fleet("config/exercises/mixed.toml")
    exercise = fleet.exercise
    pose = disnode.dead_reckon(pdu, 1.0)
    vectors = [pdu.location_ecef_m, pdu.linear_velocity_ecef_mps, pdu.orientation_rad,
               pdu.dead_reckoning.linear_acceleration_mps2,
               pdu.dead_reckoning.angular_velocity_body_rps, pose.location_ecef_m,
               pose.orientation_rad, pose.orientation, exercise.aircraft[0].position_ned_m,
               exercise.aircraft[0].velocity_body_mps]
    snapshot = fleet.snapshot(0)
    vectors += [getattr(snapshot, name) for name in ("position_ned_m", "velocity_body_mps",
                                                     "body_rates_rps", "attitude",
                                                     "velocity_ned_mps", "acceleration_ned_mps2")]
    for vector in vectors:
        assert isinstance(vector, np.ndarray) and vector.dtype == np.float64
        with pytest.raises(ValueError, match="read-only"):
            vector[0] = 1.0
    # set from any sequence of the length
    pdu.location_ecef_m = np.array([1.0, 2.0, 3.0])
    pdu.orientation_rad = (0.5, 0.25, 0.125)
    assert pdu.location_ecef_m.tolist() == [1.0, 2.0, 3.0]
    assert pdu.orientation_rad.tolist() == [0.5, 0.25, 0.125]
