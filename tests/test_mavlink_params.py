"""Parameter microservice and live tuning -- without sockets."""

import math
import struct

import pytest
from mavclient import Client
from pymavlink.dialects.v20 import ardupilotmega as mavlink

from autopilot.hal import MemoryStorage
from sitl.app.harness import Harness


def f32(x):
    return struct.unpack("<f", struct.pack("<f", x))[0]


def param_set(c, name, value, ptype=mavlink.MAV_PARAM_TYPE_REAL32):
    c.send(mavlink.MAVLink_param_set_message(1, 1, name.encode(), value, ptype))
    return c.step(1)


def test_request_list_sends_every_parameter_once_with_index_and_count():
    c = Client()
    c.send(mavlink.MAVLink_param_request_list_message(1, 1))
    c.run(2.0)
    values = c.of_type("PARAM_VALUE")
    n = len(c.fw.params)
    assert n > 100
    assert len(values) == n
    assert sorted(v.param_index for v in values) == list(range(n))
    assert {v.param_count for v in values} == {n}
    assert [v.param_id for v in values] == c.fw.params.names()


def test_request_list_is_paced():
    c = Client()
    c.send(mavlink.MAVLink_param_request_list_message(1, 1))
    per_tick = [sum(m.get_type() == "PARAM_VALUE" for m in c.step(1)) for _ in range(20)]
    assert max(per_tick) <= 2


def test_the_links_room_for_bulk_messages_is_respected():
    c = Client()
    c.link.grant_bulk(0)                      # the transport has no room: nothing goes
    c.send(mavlink.MAVLink_param_request_list_message(1, 1))
    c.run(0.5)
    assert not c.of_type("PARAM_VALUE")
    c.link.grant_bulk(5)                      # room for five, taken once (the transport grants again)
    c.run(0.5)
    assert len(c.of_type("PARAM_VALUE")) == 5 and c.link.bulk_taken() == 5 and c.link.bulk_room() == 0


def test_read_by_name_and_by_index():
    c = Client()
    c.send(mavlink.MAVLink_param_request_read_message(1, 1, b"ATC_RAT_RLL_P", -1))
    c.send(mavlink.MAVLink_param_request_read_message(1, 1, b"", 3))
    c.step(1)
    a, b = c.of_type("PARAM_VALUE")
    assert a.param_id == "ATC_RAT_RLL_P" and a.param_value == c.fw.params["ATC_RAT_RLL_P"]
    assert b.param_id == c.fw.params.name_at(3)
    c.send(mavlink.MAVLink_param_request_read_message(1, 1, b"NOPE", -1))
    c.send(mavlink.MAVLink_param_request_read_message(1, 1, b"", len(c.fw.params)))
    c.step(1)
    # as ArduCopter SITL (asked): no reply and no STATUSTEXT for a name or an index it does not have
    assert len(c.of_type("PARAM_VALUE")) == 2 and not [t for t in c.texts() if "Param" in t or "NOPE" in t]


def test_set_echoes_exactly_the_float32_stored_and_saves_it():
    storage = MemoryStorage()
    c = Client(Harness(storage=storage))
    param_set(c, "ATC_RAT_RLL_P", 0.1234567891)
    echo = c.of_type("PARAM_VALUE")[-1]
    assert echo.param_id == "ATC_RAT_RLL_P" and echo.param_type == mavlink.MAV_PARAM_TYPE_REAL32
    assert echo.param_value == f32(0.1234567891) == c.fw.params["ATC_RAT_RLL_P"]
    assert storage.values["ATC_RAT_RLL_P"] == f32(0.1234567891)


def test_integer_parameters_use_the_c_cast_encoding():
    c = Client()
    param_set(c, "ANGLE_MAX", 4500.0)                       # pymavlink sends every value as REAL32
    echo = c.of_type("PARAM_VALUE")[-1]
    assert echo.param_type == mavlink.MAV_PARAM_TYPE_INT16 and echo.param_value == 4500.0
    assert c.fw.params["ANGLE_MAX"] == 4500 and isinstance(c.fw.params["ANGLE_MAX"], int)


@pytest.mark.parametrize("name,value", [
    ("ATC_RAT_RLL_P", math.nan),
    ("ATC_RAT_RLL_P", math.inf),
    ("ATC_RAT_RLL_P", -math.inf),
    ("FLTMODE1", math.nan),
    ("NOT_A_PARAM", 1.0),
])
def test_a_set_arducopter_ignores_gets_no_reply_and_changes_nothing(name, value):
    """As GCS_MAVLINK::handle_param_set, asked of the binary: a NaN or an infinity, or an unknown name, is
    dropped without a PARAM_VALUE or a STATUSTEXT (a client that then reads the parameter gets its real value,
    not a stale echo taken for an answer)."""
    storage = MemoryStorage()
    c = Client(Harness(storage=storage))
    before = c.fw.params.values()
    param_set(c, name, value)
    assert not c.of_type("PARAM_VALUE") and not [t for t in c.texts() if "Param" in t or name in t]
    assert c.fw.params.values() == before and name not in storage.values


@pytest.mark.parametrize("name,value,stored", [
    ("ATC_RAT_RLL_P", -5.0, -5.0),          # beyond the documented 0.01..0.5: stored as sent
    ("ATC_RAT_RLL_P", 1e38, 9.999999680285692e37),
    ("FLTMODE1", 300.0, 127.0),             # INT8: clamped to the type
    ("FLTMODE1", -2.7, -2.0),               # truncated
    ("ANGLE_MAX", 3100.5, 3100.0),
    ("ANGLE_MAX", 20000.0, 20000.0),
])
def test_a_finite_set_is_stored_as_arducopter_stores_it(name, value, stored):
    storage = MemoryStorage()
    c = Client(Harness(storage=storage))
    param_set(c, name, value)
    echo = c.of_type("PARAM_VALUE")[-1]
    assert echo.param_id == name and echo.param_value == stored == c.fw.params[name]
    assert storage.values[name] == stored


def test_saved_parameters_survive_a_new_firmware_on_the_same_storage():
    storage = MemoryStorage()
    c = Client(Harness(storage=storage))
    param_set(c, "PSC_POSZ_P", 1.5)
    param_set(c, "DISARM_DELAY", 7.0)
    h2 = Harness(storage=storage)
    assert h2.firmware.params["PSC_POSZ_P"] == 1.5 and h2.firmware.params["DISARM_DELAY"] == 7


def test_a_gain_set_in_flight_changes_the_flying_controller():
    def roll_response(new_p=None):
        c = Client()
        c.h.start_hover()
        c.run(1.0)
        if new_p is not None:
            param_set(c, "ATC_RAT_RLL_P", new_p)
        c.fw.set_position_target((0.0, 2.0, -10.0), 0.0)
        trace = []
        for _ in range(800):
            c.step(1)
            trace.append(c.h.vehicle.state.p)
        return max(trace)
    base, tuned = roll_response(), roll_response(5.0)
    assert abs(tuned - base) > 0.05 * base


def test_names_and_indices_never_change_while_running():
    c = Client()
    names = c.fw.params.names()
    param_set(c, "ATC_RAT_RLL_P", 0.3)
    param_set(c, "NOT_A_PARAM", 1.0)
    assert c.fw.params.names() == names


def test_stream_rate_and_identity_parameters_exist():
    c = Client()
    for name in ("SYSID_THISMAV", "SR0_POSITION", "SR1_EXTRA1", "LAND_SPEED", "RTL_ALT", "DISARM_DELAY",
                 "WPNAV_SPEED", "WPNAV_SPEED_UP", "WPNAV_SPEED_DN", "WPNAV_ACCEL"):
        assert name in c.fw.params


def ftp(c, opcode, data=b"", session=0, size=None, offset=0, seq=7):
    """Send one FTP request; returns the decoded replies (seq, session, opcode, size, req_opcode, burst, offset,
    data)."""
    body = bytes(data)
    header = struct.pack("<HBBBBBBI", seq, session, opcode, len(body) if size is None else size, 0, 0, 0, offset)
    c.send(mavlink.MAVLink_file_transfer_protocol_message(0, 1, 1, list(header + body.ljust(239, b"\0"))))
    replies = []
    for m in c.step(1):
        if m.get_type() == "FILE_TRANSFER_PROTOCOL":
            p = bytes(m.payload)
            fields = struct.unpack_from("<HBBBBBBI", p)
            replies.append((*fields[:6], fields[7], p[12:12 + fields[3]]))
    return replies


def test_ftp_serves_param_pck_as_arducopter_and_pymavlink_decodes_it():
    from pymavlink.mavftp import MAVFTP
    c = Client()
    (open_reply,) = ftp(c, 4, b"@PARAM/param.pck?withdefaults=1", session=19)
    seq, session, opcode, size, req, _burst, _offset, data = open_reply
    assert (seq, session, opcode, size, req) == (8, 19, 128, 4, 4)   # ACK in the client's session, with the size
    file_size = struct.unpack("<I", data)[0]
    replies = []
    while not replies or (replies[-1][2] == 128 and len(replies[-1][7]) == 239):   # as a client: burst on
        offset = replies[-1][6] + len(replies[-1][7]) if replies else 0
        burst = ftp(c, 15, session=session, size=239, offset=offset)                # BurstReadFile
        assert len(burst) <= 8 and burst[-1][5] == 1 or burst[-1][2] == 129       # each burst completes
        replies += [r for r in burst if r[2] == 128]
        if burst[-1][2] == 129:
            break
    assert all(r[4] == 15 for r in replies)
    blob = b"".join(r[7] for r in replies)
    assert len(blob) == file_size and [r[6] for r in replies] == list(range(0, file_size, 239))
    decoded = MAVFTP.ftp_param_decode(blob)
    values = {name.decode() if isinstance(name, bytes) else name: v for name, v, _t in decoded.params}
    assert len(values) == len(c.fw.params.names())
    for name in c.fw.params.names():
        assert values[name] == pytest.approx(c.fw.params[name], rel=1e-6)
    assert ftp(c, 5, session=session, size=100, offset=0)[0][2:4] == (129, 1)   # another read size: refused
    assert ftp(c, 5, session=session, size=239, offset=file_size)[0][7] == bytes([6])   # EOF
    assert ftp(c, 1, session=session)[0][2] == 128                             # TerminateSession
    assert ftp(c, 5, session=session, size=239)[0][7] == bytes([4])           # the session is gone


def test_ftp_range_query_and_block_padding():
    from pymavlink.mavftp import MAVFTP
    c = Client()
    session = ftp(c, 4, b"@PARAM/param.pck?start=10&count=5", session=3)[0][1]
    blob = b"".join(r[7] for r in ftp(c, 15, session=session, size=40))
    names = [n.decode() if isinstance(n, bytes) else n for n, _v, _t in MAVFTP.ftp_param_decode(blob).params]
    assert names == c.fw.params.names()[10:15]
    assert struct.unpack_from("<HHH", blob) == (0x671B, 5, len(c.fw.params.names()))


def test_ftp_refuses_what_arducopter_refuses():
    c = Client()
    assert ftp(c, 4, b"/APM/LOGS/00000001.BIN")[0][7] == bytes([10])     # not a file here: FileNotFound
    assert ftp(c, 6, b"@PARAM/x")[0][2:4] == (129, 1)                     # CreateFile: nothing is writable
    assert ftp(c, 99)[0][7] == bytes([7])                                 # UnknownCommand
    assert ftp(c, 3, b"@PARAM")[0][7].startswith(b"Fparam.pck\t")        # ListDirectory
    other = Client(c.h, sysid=254)
    assert ftp(c, 4, b"@PARAM/param.pck", session=1)[0][2] == 128
    assert ftp(other, 4, b"@PARAM/param.pck", session=2)[0][7] == bytes([5])   # one session at a time
    assert ftp(other, 2)[0][2] == 128                                          # ResetSessions
    assert ftp(other, 4, b"@PARAM/param.pck", session=2)[0][2] == 128
    assert (c.fw.armed, c.fw.mode.name) == (False, "GUIDED")


def test_ftp_lists_the_root_as_arducopter_sitl_does():
    """Asked of the binary: ``list /`` gives ., .., terrain, @ROMFS and @SYS, then EOF at the next offset."""
    c = Client()
    (reply,) = ftp(c, 3, b"/")
    assert reply[2] == 128 and reply[7].split(b"\0")[:-1] == [b"D.", b"D..", b"Dterrain", b"D@ROMFS", b"D@SYS"]
    (more,) = ftp(c, 3, b"/", offset=5, seq=8)
    assert more[2:4] == (129, 1) and more[7] == bytes([6])                      # EOF
    (part,) = ftp(c, 3, b"/", offset=3, seq=9)
    assert part[7].split(b"\0")[:-1] == [b"D@ROMFS", b"D@SYS"]
    assert ftp(c, 3, b"@SYS", seq=10)[0][7].split(b"\0")[:-1] == [b"D.", b"D.."]
    assert ftp(c, 3, b"/no/such/folder", seq=11)[0][7] == bytes([10])          # FileNotFound


def test_ftp_serves_the_mission_as_ap_filesystem_mission_does():
    from test_mavlink_missions import C, item, upload
    c = Client()
    plan = [item(c, 0, C.MAV_CMD_NAV_WAYPOINT), item(c, 1, C.MAV_CMD_NAV_TAKEOFF, alt=10),
            item(c, 2, C.MAV_CMD_NAV_WAYPOINT, 20, 0, 10), item(c, 3, C.MAV_CMD_NAV_RETURN_TO_LAUNCH)]
    assert upload(c, plan).type == 0
    (open_reply,) = ftp(c, 4, b"@MISSION/mission.dat", session=3)
    assert open_reply[2] == 128 and struct.unpack("<I", open_reply[7])[0] == 1024 * 1024   # stat's fixed size
    blob, offset = b"", 0
    while True:
        (r,) = ftp(c, 5, session=3, size=239, offset=offset)
        if r[2] == 129:
            assert r[7] == bytes([6])                          # read to the EOF error
            break
        blob += r[7]
        offset += len(r[7])
    magic, mtype, options, start, count = struct.unpack_from("<HHHHH", blob)
    assert (magic, mtype, options, start, count) == (0x763D, 0, 0, 0, 4) and len(blob) == 10 + 4 * 38
    unpack = mavlink.MAVLink_mission_item_int_message.unpacker.unpack     # the MISSION_ITEM_INT payload, packed
    items = [unpack(blob[10 + 38 * i:10 + 38 * (i + 1)]) for i in range(4)]
    # fields in wire order: param1-4, x, y, z, seq, command, target system/component, frame, current, ...
    assert [(it[7], it[8]) for it in items] == [(0, 16), (1, 22), (2, 16), (3, 20)]
    assert items[2][4:7] == (plan[2].x, plan[2].y, pytest.approx(10.0))
    (fence,) = ftp(c, 4, b"@MISSION/fence.dat", session=3)            # reopening in the session: another file
    (r,) = ftp(c, 5, session=3, size=239, offset=0)
    assert struct.unpack_from("<HHHHH", r[7]) == (0x763D, 1, 0, 0, 0)


def test_ftp_mission_file_follows_a_new_upload_and_a_new_home():
    from test_mavlink_missions import C, item, upload

    from autopilot.geo import Location

    def count_and_home():
        (r,) = ftp(c, 4, b"@MISSION/mission.dat", session=2)
        (r,) = ftp(c, 5, session=2, size=239, offset=0)
        home = mavlink.MAVLink_mission_item_int_message.unpacker.unpack(r[7][10:48])
        return struct.unpack_from("<HHHHH", r[7])[4], home[4]

    c = Client()
    assert count_and_home() == (1, int(round(c.fw.home.lat_deg * 1e7)))
    assert count_and_home() == (1, int(round(c.fw.home.lat_deg * 1e7)))      # the kept copy, the same
    upload(c, [item(c, 0, C.MAV_CMD_NAV_WAYPOINT), item(c, 1, C.MAV_CMD_NAV_TAKEOFF, alt=10)])
    assert count_and_home()[0] == 2
    c.fw.set_home(Location(-35.0, 149.0, 584.0))
    assert count_and_home() == (2, -350000000)
