"""MAVLink 2 signing as ArduPilot's: socket-free, with pymavlink's signing as the client."""

import hashlib
import time

import pytest
from mavclient import Client
from pymavlink.dialects.v20 import ardupilotmega as mavlink

from autopilot.hal import MemoryStorage
from autopilot.mavlink.signing import ONE_MINUTE, timestamp_of
from sitl.app.harness import Harness
from sitl.link.storage import KeyFile, signing_key_from_text

KEY = hashlib.sha256(b"correct horse").digest()
ARM = mavlink.MAV_CMD_COMPONENT_ARM_DISARM
NOW_US = int(time.time() * 1e6)


def signed_client(key=KEY, storage=None, **kw) -> Client:
    h = Harness(storage=storage or MemoryStorage(), unix_epoch_us=NOW_US, signing_key=KEY, **kw)
    c = Client(h)
    sign(c, key)
    return c


def sign(c: Client, key, link_id=0, timestamp=None):
    s = c.mav.signing
    s.secret_key, s.sign_outgoing, s.link_id = key, key is not None, link_id
    s.timestamp = timestamp_of(NOW_US) if timestamp is None else timestamp


def test_unsigned_and_wrongly_signed_commands_are_refused_and_signed_ones_executed():
    c = signed_client()
    sign(c, None)
    c.command_long(ARM, 1)
    sign(c, hashlib.sha256(b"wrong").digest())
    c.command_long(ARM, 1)
    c.step(2)
    assert not c.acks() and not c.fw.armed
    assert c.fw.gcs.signing.refused == 2
    sign(c, KEY)
    c.command_long(ARM, 1)
    c.step(2)
    assert c.acks(ARM)[-1].result == mavlink.MAV_RESULT_ACCEPTED and c.fw.armed


def test_a_replayed_frame_is_refused():
    c = signed_client()
    c.command_long(ARM, 1)
    c.step(2)
    c.fw.disarm()
    mav = mavlink.MAVLink(None, srcSystem=255, srcComponent=190)      # the same stream (link 0, 255, 190)
    mav.signing.secret_key, mav.signing.sign_outgoing = KEY, True
    mav.signing.timestamp = c.mav.signing.timestamp - 1               # the timestamp the arm command used
    c.link.deliver(mavlink.MAVLink_command_long_message(1, 1, ARM, 0, 1, 0, 0, 0, 0, 0, 0).pack(mav))
    c.step(2)
    assert not c.fw.armed and c.fw.gcs.signing.refused == 1


def test_the_vehicle_signs_what_it_sends():
    c = signed_client()
    c.parser.signing.secret_key = KEY                    # a client with the key verifies every packet
    c.parser.signing.timestamp = timestamp_of(NOW_US)
    c.received.clear()                                   # what came before the client had the key
    c.run(1.0)
    assert c.of_type("HEARTBEAT") and c.parser.signing.badsig_count == 0
    assert all(m._signed for m in c.received)


def test_radio_status_is_taken_unsigned():
    c = signed_client()
    sign(c, None)
    c.send(mavlink.MAVLink_radio_status_message(200, 190, 0, 0, 100, 0, 0))
    c.step(1)
    assert c.fw.gcs.signing.refused == 0


def test_a_forged_packet_with_a_future_timestamp_does_not_lock_out_the_ground_station():
    c = signed_client()
    forger = mavlink.MAVLink(None, srcSystem=255, srcComponent=190)
    forger.signing.secret_key, forger.signing.sign_outgoing = b"\x01" * 32, True
    forger.signing.timestamp = (1 << 48) - 10
    c.link.deliver(mavlink.MAVLink_command_long_message(1, 1, ARM, 0, 1, 0, 0, 0, 0, 0, 0).pack(forger))
    c.step(1)
    c.command_long(ARM, 1)                               # the real one, same stream, today's time
    c.step(2)
    assert c.fw.armed


def test_setup_signing_stores_the_key_then_refuses_unsigned_and_zeros_turn_it_off():
    storage = MemoryStorage()
    c = Client(Harness(storage=storage, unix_epoch_us=NOW_US))
    ts = timestamp_of(NOW_US)
    c.send(mavlink.MAVLink_setup_signing_message(1, 1, list(KEY), ts))
    c.step(2)
    assert storage.signing_key == (KEY, ts) and c.fw.gcs.signing.active
    c.command_long(ARM, 1)
    c.step(2)
    assert not c.fw.armed                                # unsigned now
    sign(c, KEY)
    c.send(mavlink.MAVLink_setup_signing_message(1, 1, [0] * 32, 0))
    c.step(2)
    assert not c.fw.gcs.signing.active
    sign(c, None)
    c.command_long(ARM, 1)
    c.step(2)
    assert c.fw.armed


def test_setup_signing_never_reaches_a_log_and_its_key_is_never_sent():
    c = Client(Harness(unix_epoch_us=NOW_US))
    logged = []
    c.link.on_accept = logged.append
    c.send(mavlink.MAVLink_setup_signing_message(1, 1, list(KEY), timestamp_of(NOW_US)))
    c.command_long(mavlink.MAV_CMD_REQUEST_MESSAGE, 0)
    c.step(2)
    assert len(logged) == 0                              # the command was refused: unsigned after the key
    assert not any(KEY in raw for raw in c.raw)


def test_a_timestamp_out_of_range_is_refused():
    c = Client(Harness(unix_epoch_us=NOW_US))
    c.send(mavlink.MAVLink_setup_signing_message(1, 1, list(KEY), 1 << 60))
    c.run(0.5)
    assert not c.fw.gcs.signing.active and c.of_type("HEARTBEAT")


def test_a_restart_resumes_a_minute_past_the_saved_timestamp(tmp_path):
    kf = KeyFile(tmp_path / "signing-0.key")
    future = timestamp_of(NOW_US) + 10 * ONE_MINUTE
    kf.save_key((KEY, future))
    assert (tmp_path / "signing-0.key").stat().st_mode & 0o077 == 0       # the owner's only
    c = Client(Harness(key_storage=KeyFile(tmp_path / "signing-0.key"), unix_epoch_us=NOW_US))
    assert c.fw.gcs.signing.key == KEY and c.fw.gcs.signing.timestamp == future + ONE_MINUTE


@pytest.mark.parametrize("content", ['{"secret_key": "zz", "timestamp": 1}', "not json", '{"timestamp": 5}'])
def test_a_bad_key_file_is_set_aside(tmp_path, content):
    (tmp_path / "signing-0.key").write_text(content)
    kf = KeyFile(tmp_path / "signing-0.key")
    assert kf.load_key() is None
    assert (tmp_path / "signing-0.key.bad-1").exists() and kf.warnings


def test_passphrases_hash_as_mavproxy_and_hex_is_taken_as_is():
    assert signing_key_from_text("secret") == hashlib.sha256(b"secret").digest()
    assert signing_key_from_text(KEY.hex()) == KEY
