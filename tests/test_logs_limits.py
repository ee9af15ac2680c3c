"""Flight logs under a size limit and a full disk: logging stops, the flight goes on."""

import errno

from emuproc import free_udp_port

from sitl.app.emulator import Emulator, EmulatorConfig
from sitl.link.logs import FlightLog, read_truth


def _emulator(tmp_path, **kw):
    cfg = EmulatorConfig(outs=[("127.0.0.1", free_udp_port())], serves=[], speedup=None, workdir=str(tmp_path),
                         log_dir=str(tmp_path / "logs"), **kw)
    return Emulator(cfg, log=lambda text: None, warn=lambda text: None)


def test_logging_stops_at_its_size_limit_and_the_flight_goes_on(tmp_path):
    emu = _emulator(tmp_path, log_max_mb=0.05)
    try:
        emu.run(duration=4.0)
        fw = emu.firmware
        log = emu.flight_log
        assert log.stopped and "size limit" in log.stopped
        assert any("Logging stopped" in text for _, _, text in fw.events)
        assert fw.time_us >= 3_900_000                         # the loop ran on
        size = log.truth_path.stat().st_size + log.tlog_path.stat().st_size
        assert 50_000 - 8 * 29 <= size < 60_000                 # (the truth log stops at a whole row)
        assert len(read_truth(log.truth_path)["time_s"]) > 10   # what was written stays readable
    finally:
        emu.close()


class FullDisk:
    """A file on a disk that fills up after ``room`` bytes."""

    def __init__(self, room):
        self.room = room

    def write(self, data):
        self.room -= len(data)
        if self.room < 0:
            raise OSError(errno.ENOSPC, "No space left on device")

    def close(self):
        raise OSError(errno.ENOSPC, "No space left on device")


def test_a_full_disk_stops_logging_without_an_exception(tmp_path):
    emu = _emulator(tmp_path)
    try:
        emu.flight_log._truth = FullDisk(5000)
        emu.run(duration=2.0)
        assert "No space left" in emu.flight_log.stopped
        assert any("Logging stopped" in text for _, _, text in emu.firmware.events)
        assert emu.firmware.time_us >= 1_900_000
    finally:
        emu.close()


def test_a_stopped_log_ignores_further_writes(tmp_path):
    log = FlightLog(tmp_path, max_bytes=100)
    log.outgoing(b"x" * 200)
    assert log.stopped
    log.outgoing(b"y" * 10)
    log.close()
    assert log.tlog_path.stat().st_size == 208                 # stamp + the first packet only


def test_the_truth_log_holds_every_loop_period_once_closed(tmp_path):
    emu = _emulator(tmp_path)
    try:
        emu.run(duration=2.5)                       # 1000 periods: two whole batches and a part
    finally:
        emu.close()
    t = read_truth(emu.flight_log.truth_path)["time_s"]
    assert len(t) == 1000 and abs(t[0] - 0.0025) < 1e-12 and abs(t[-1] - 2.5) < 1e-9   # after each step


def test_a_block_of_frames_goes_to_the_tlog_each_after_its_own_stamp(tmp_path):
    """The flight core's frames of a run (FlightLog.outgoing_frames): each one after the big-endian time
    stamp of the period it describes, in order, as mavlogdump reads a .tlog."""
    import random
    import struct

    log = FlightLog(tmp_path, start_unix=1_766_000_000.123456, truth=False)
    rng = random.Random(1)
    frames = [bytes(rng.randrange(256) for _ in range(rng.randint(12, 60))) for _ in range(37)]
    ends = [sum(len(f) for f in frames[:k + 1]) for k in range(len(frames))]
    times = sorted(rng.randint(0, 10**9) for _ in frames)
    log.outgoing_frames(b"".join(frames), ends, times)
    log.outgoing_frames(b"", [], [])
    log.close()
    start_us = int(log.start_unix * 1e6)
    assert log.tlog_path.read_bytes() == b"".join(struct.pack(">Q", start_us + t) + f for f, t in zip(frames, times))
    assert log.truth_path is None and not list(tmp_path.glob("*-truth.f64"))
