"""Durability of what the vehicle acknowledges, and files read back through the upload validators."""

import json
import threading
import time

import pytest
from mavclient import Client
from pymavlink.dialects.v20 import ardupilotmega as mavlink

from autopilot.hal import MemoryStorage
from autopilot.mission import MISSION
from autopilot.params import to_float32
from sitl.app.harness import Harness
from sitl.link import storage as storage_mod
from sitl.link.storage import BackgroundWriter, FileStorage, MissionFile


class BrokenStorage(MemoryStorage):
    """A disk that is full: every save raises."""

    def save(self, values):
        raise OSError(28, "No space left on device")

    def save_missions(self, missions):
        raise OSError(28, "No space left on device")


def param_set(c, name, value):
    c.send(mavlink.MAVLink_param_set_message(1, 1, name.encode(), value, mavlink.MAV_PARAM_TYPE_REAL32))


def waypoint(seq, z=10.0):
    return mavlink.MAVLink_mission_item_int_message(1, 1, seq, mavlink.MAV_FRAME_GLOBAL_RELATIVE_ALT_INT,
                                                    mavlink.MAV_CMD_NAV_WAYPOINT, 0, 1, 0, 0, 0, 0,
                                                    -353632610, 1491652300, z, 0)


def upload(c, n=3):
    c.send(mavlink.MAVLink_mission_count_message(1, 1, n, 0))
    for seq in range(n):
        c.send(waypoint(seq))
    c.step(n + 2)


def test_a_value_that_cannot_be_saved_is_not_applied_and_the_echo_says_so():
    c = Client(Harness(storage=BrokenStorage()))
    before = c.fw.params["ATC_ANG_RLL_P"]
    param_set(c, "ATC_ANG_RLL_P", 7.5)
    c.step(2)
    assert c.fw.params["ATC_ANG_RLL_P"] == before
    echo = c.of_type("PARAM_VALUE")[-1]
    assert echo.param_id == "ATC_ANG_RLL_P" and echo.param_value == before
    assert any("not saved" in t and "No space left" in t for t in c.texts())


def test_a_plan_that_cannot_be_saved_is_not_taken():
    storage = BrokenStorage()
    c = Client(Harness(storage=storage))
    upload(c)
    assert c.of_type("MISSION_ACK")[-1].type == mavlink.MAV_MISSION_ERROR
    assert c.fw.missions.count(MISSION) == 0
    c.send(mavlink.MAVLink_mission_request_list_message(1, 1, 0))
    c.step(1)
    assert c.of_type("MISSION_COUNT")[-1].count == 1          # home only: the plan was not taken


def _file_client(tmp_path, writer):
    st = FileStorage(tmp_path / "eeprom-0.parm", writer)
    mf = MissionFile(tmp_path / "mission-0.json", writer)
    return Client(Harness(storage=st, mission_storage=mf)), st, mf


def _step_until(c, cond, wall_s=10.0):
    """Step while the background writer works (it runs in wall time, the loop in lockstep)."""
    end = time.monotonic() + wall_s
    while time.monotonic() < end:
        c.step(1)
        if cond():
            return True
        time.sleep(0.001)
    return False


def test_the_echo_comes_once_the_value_is_on_disk_and_the_loop_never_writes(tmp_path, monkeypatch):
    threads = []
    real = storage_mod.atomic_write
    monkeypatch.setattr(storage_mod, "atomic_write", lambda p, t: (threads.append(threading.current_thread()),
                                                                     real(p, t)))
    writer = BackgroundWriter()
    try:
        c, st, mf = _file_client(tmp_path, writer)
        for i in range(500):                                   # a flood of sets, ten a tick
            param_set(c, "ATC_ANG_RLL_P", 4.0 + i * 0.01)
            if i % 10 == 9:
                c.step(1)
        assert _step_until(c, lambda: c.fw.persistence.pending == 0)
        assert writer.flush()
        assert threads and threading.main_thread() not in threads
        assert len(threads) < 500                               # coalesced
        last = to_float32(4.0 + 499 * 0.01)
        assert c.fw.params["ATC_ANG_RLL_P"] == last
        assert FileStorage(tmp_path / "eeprom-0.parm").load()["ATC_ANG_RLL_P"] == last
        echoes = [m for m in c.of_type("PARAM_VALUE") if m.param_id == "ATC_ANG_RLL_P"]
        assert len(echoes) == 500 and echoes[-1].param_value == last
    finally:
        writer.close()


def test_an_unwritable_workdir_in_the_background_refuses_the_value(tmp_path):
    blocker = tmp_path / "not-a-folder"
    blocker.write_text("")
    writer = BackgroundWriter()
    try:
        c, st, mf = _file_client(blocker, writer)            # its folder is a file: every save fails
        before = c.fw.params["ATC_ANG_RLL_P"]
        param_set(c, "ATC_ANG_RLL_P", 7.5)
        upload(c)
        assert _step_until(c, lambda: c.fw.persistence.pending == 0)
        assert c.fw.params["ATC_ANG_RLL_P"] == before
        assert c.of_type("PARAM_VALUE")[-1].param_value == before
        assert c.of_type("MISSION_ACK")[-1].type == mavlink.MAV_MISSION_ERROR
        assert c.fw.missions.count(MISSION) == 0
    finally:
        writer.close()


def test_an_acknowledged_plan_and_value_survive_a_restart(tmp_path):
    writer = BackgroundWriter()
    try:
        c, st, mf = _file_client(tmp_path, writer)
        param_set(c, "ATC_ANG_RLL_P", 7.5)
        upload(c)
        assert _step_until(c, lambda: c.of_type("MISSION_ACK") and c.fw.persistence.pending == 0)
        assert c.of_type("MISSION_ACK")[-1].type == mavlink.MAV_MISSION_ACCEPTED
        assert c.fw.params["ATC_ANG_RLL_P"] == 7.5
    finally:
        writer.close()
    c2, _, _ = _file_client(tmp_path, None)
    assert c2.fw.params["ATC_ANG_RLL_P"] == 7.5 and c2.fw.missions.count(MISSION) == 3


@pytest.mark.parametrize("field, value", [("z", float("nan")), ("x", 10**12), ("x", "abc"), ("command", -1),
                                          ("param1", None), ("seq", 7)])
def test_a_corrupt_saved_mission_is_set_aside_and_the_vehicle_starts_with_none(tmp_path, field, value):
    c, _, _ = _file_client(tmp_path, None)
    upload(c)
    path = tmp_path / "mission-0.json"
    data = json.loads(path.read_text())
    data["0"][1][field] = value
    path.write_text(json.dumps(data))
    c2, _, mf = _file_client(tmp_path, None)
    assert c2.fw.missions.count(MISSION) == 0
    assert not path.exists() and (tmp_path / "mission-0.json.bad-1").exists()
    assert any("mission-0.json" in w and "item 1" in w for w in mf.warnings)
    c2.command_long(mavlink.MAV_CMD_MISSION_START)
    c2.send(mavlink.MAVLink_mission_request_int_message(1, 1, 1, 0))
    c2.step(2)
    assert c2.acks(mavlink.MAV_CMD_MISSION_START)[-1].result == mavlink.MAV_RESULT_DENIED
    assert c2.of_type("MISSION_ACK")[-1].type == mavlink.MAV_MISSION_INVALID_SEQUENCE


def test_bad_json_names_the_line_and_is_kept(tmp_path):
    path = tmp_path / "mission-0.json"
    path.write_text('{"0": [\n  {"seq": 0,\n  oops\n]}\n')
    mf = MissionFile(path)
    assert mf.load_missions() == {}
    assert any("mission-0.json:3" in w for w in mf.warnings)
    assert (tmp_path / "mission-0.json.bad-1").read_text().startswith('{"0"')


def test_a_parameter_file_that_is_not_utf8_names_the_file_and_is_kept(tmp_path):
    path = tmp_path / "eeprom-0.parm"
    path.write_bytes(b"ATC_ANG_RLL_P 7.5\nPSC\xff 1\n")
    st = FileStorage(path)
    assert st.load() == {}
    assert any(str(path) in w and "UTF-8" in w for w in st.warnings)
    assert (tmp_path / "eeprom-0.parm.bad-1").exists()


def test_a_saved_value_that_is_not_finite_sets_the_file_aside_and_starts_at_defaults(tmp_path):
    path = tmp_path / "eeprom-0.parm"
    path.write_text("ATC_ANG_RLL_P 7.5\nARMING_CHECK nan\n")
    st = FileStorage(path)
    c = Client(Harness(storage=st))
    assert c.fw.params["ATC_ANG_RLL_P"] == c.fw.params.spec("ATC_ANG_RLL_P").default
    assert any("ARMING_CHECK" in w and "defaults" in w for w in st.warnings)
    assert (tmp_path / "eeprom-0.parm.bad-1").read_text() == "ATC_ANG_RLL_P 7.5\nARMING_CHECK nan\n"


def test_a_saved_value_beyond_its_documented_range_is_kept_as_arducopter_keeps_it(tmp_path):
    path = tmp_path / "eeprom-0.parm"
    path.write_text("ATC_ANG_RLL_P 7.5\nARMING_CHECK 9\nFLTMODE1 300\n")
    st = FileStorage(path)
    c = Client(Harness(storage=st))
    assert (c.fw.params["ATC_ANG_RLL_P"], c.fw.params["ARMING_CHECK"], c.fw.params["FLTMODE1"]) == (7.5, 9, 127)
    assert not st.warnings


def test_temporary_files_of_a_killed_save_are_removed_at_start(tmp_path):
    (tmp_path / "eeprom-0.parm.abc123.tmp").write_text("half")
    (tmp_path / "mission-0.json.xyz.tmp").write_text("half")
    (tmp_path / "other.tmp").write_text("not ours")
    st, mf = FileStorage(tmp_path / "eeprom-0.parm"), MissionFile(tmp_path / "mission-0.json")
    assert sorted(p.name for p in tmp_path.iterdir()) == ["other.tmp"]
    assert len(st.warnings) == 1 and len(mf.warnings) == 1


class SlowDisk(MemoryStorage):
    """A disk whose background writes finish only when :meth:`release` says (``fail``: with an error)."""

    asynchronous = True

    def __init__(self):
        super().__init__()
        self.queued, self.done = [], []

    def save(self, values, token):
        self.queued.append((token, lambda: MemoryStorage.save(self, values)))

    def save_missions(self, missions, token):
        self.queued.append((token, lambda: MemoryStorage.save_missions(self, missions)))

    def release(self, fail=None):
        for token, write in self.queued:
            if fail is None:
                write()
            self.done.append((token, fail))
        self.queued = []

    def finished(self):
        done, self.done = self.done, []
        return done


def test_a_request_right_after_a_change_sees_it_and_the_ack_waits_for_the_disk():
    """As ArduCopter (an unchanged tutorial script): MISSION_CLEAR_ALL then at once MISSION_REQUEST_LIST reads
    count 0, and PARAM_SET then PARAM_REQUEST_READ reads the new value, while the saves are still under way."""
    disk = SlowDisk()
    c = Client(Harness(storage=disk, mission_storage=disk))
    upload(c, 6)
    disk.release()
    c.step(2)
    assert c.of_type("MISSION_ACK")[-1].type == mavlink.MAV_MISSION_ACCEPTED
    n_acks = len(c.of_type("MISSION_ACK"))
    c.send(mavlink.MAVLink_mission_clear_all_message(1, 1, 0))
    c.send(mavlink.MAVLink_mission_request_list_message(1, 1, 0))
    param_set(c, "ATC_ANG_RLL_P", 7.5)
    c.send(mavlink.MAVLink_param_request_read_message(1, 1, b"ATC_ANG_RLL_P", -1))
    c.step(3)
    assert disk.queued                                        # the saves are not durable yet ...
    assert c.of_type("MISSION_COUNT")[-1].count == 0          # ... and the requests see the changes
    reads = [m for m in c.of_type("PARAM_VALUE") if m.param_id == "ATC_ANG_RLL_P"]
    assert [m.param_value for m in reads] == [7.5] and reads[0].param_index == 65535
    assert len(c.of_type("MISSION_ACK")) == n_acks            # the acknowledgements wait for the disk
    disk.release()
    c.step(2)
    assert c.of_type("MISSION_ACK")[-1].type == mavlink.MAV_MISSION_ACCEPTED
    assert [m.param_value for m in c.of_type("PARAM_VALUE") if m.param_id == "ATC_ANG_RLL_P"] == [7.5, 7.5]
    assert disk.load()["ATC_ANG_RLL_P"] == 7.5 and disk.load_missions()["0"] == []


def test_a_change_the_disk_refuses_in_the_background_goes_back_to_the_disk():
    disk = SlowDisk()
    c = Client(Harness(storage=disk, mission_storage=disk))
    before = c.fw.params["ATC_ANG_RLL_P"]
    param_set(c, "ATC_ANG_RLL_P", 7.5)
    upload(c, 3)
    assert c.fw.params["ATC_ANG_RLL_P"] == 7.5 and c.fw.missions.count(MISSION) == 3
    disk.release(fail="No space left on device")
    c.step(2)
    assert c.fw.params["ATC_ANG_RLL_P"] == before and c.fw.missions.count(MISSION) == 0
    assert c.of_type("PARAM_VALUE")[-1].param_value == before
    assert c.of_type("MISSION_ACK")[-1].type == mavlink.MAV_MISSION_ERROR
    assert any("not saved" in t and "No space left" in t for t in c.texts())
