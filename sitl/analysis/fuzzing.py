"""Fuzzed MAVLink for the fuzz suite and ``tools/fuzz.py``: every message of the dialect with random and
extreme field values, and mutated valid frames, from a seeded generator (same seed, same frames).

Values are chosen to hurt: each integer field its type's minimum, maximum, 0 or a random value; each
float NaN, +-inf, +-1e30, 0, a small whole number or a random one; strings random bytes, real
parameter names or nothing; targets mostly this vehicle, so that the handlers are reached; commands and
parameter names mostly ones the vehicle knows, so that their validation is what gets tested.
"""

from __future__ import annotations

import math
import random
import time
from dataclasses import dataclass, field

from pymavlink.dialects.v20 import ardupilotmega as mavlink

from autopilot.params import to_float32

_INT_RANGES = {
    "uint8_t": (0, 255), "int8_t": (-128, 127), "uint16_t": (0, 65535), "int16_t": (-32768, 32767),
    "uint32_t": (0, 2**32 - 1), "int32_t": (-2**31, 2**31 - 1), "uint64_t": (0, 2**64 - 1),
    "int64_t": (-2**63, 2**63 - 1),
}
_FLOATS = (float("nan"), float("inf"), float("-inf"), 1e30, -1e30, 3.4e38, 0.0, -0.0, 1e-30)
MESSAGE_CLASSES = sorted(mavlink.mavlink_map.values(), key=lambda c: c.id)


class Fuzzer:
    def __init__(self, seed: int, sysid: int = 1, commands=(), param_names=(), exclude=(), favour=()):
        """``favour``: message names (those the vehicle handles) that make up 60 % of the messages."""
        self.rng = random.Random(seed)
        self.sysid = sysid
        self.commands = sorted(commands)
        self.param_names = sorted(param_names)
        self.classes = [c for c in MESSAGE_CLASSES if c.msgname not in set(exclude)]
        self.favoured = [c for c in self.classes if c.msgname in set(favour)]
        self.encoder = mavlink.MAVLink(None, srcSystem=255, srcComponent=190)

    # --- values -----------------------------------------------------------------------------
    def _int(self, ftype: str) -> int:
        lo, hi = _INT_RANGES[ftype]
        r = self.rng.random()
        if r < 0.15:
            return lo
        if r < 0.3:
            return hi
        if r < 0.45:
            return 0
        if r < 0.6:
            return max(lo, min(hi, self.rng.randint(-3, 20)))
        return self.rng.randint(lo, hi)

    def _float(self) -> float:
        r = self.rng.random()
        if r < 0.4:
            return self.rng.choice(_FLOATS)
        if r < 0.6:
            return float(self.rng.randint(-5, 400))
        if r < 0.8:
            return self.rng.uniform(-1e7, 1e7)
        return self.rng.gauss(0.0, 10.0)

    def _value(self, name: str, ftype: str, length: int):
        if ftype == "char":
            if name == "param_id" and self.param_names and self.rng.random() < 0.6:
                return self.rng.choice(self.param_names).encode()
            return bytes(self.rng.randrange(256) for _ in range(self.rng.randint(0, length)))
        if length and ftype != "char":
            one = self._float if ftype in ("float", "double") else (lambda: self._int(ftype))
            return [one() for _ in range(length)]
        if name in ("target_system", "target") and self.rng.random() < 0.8:
            return self.rng.choice((0, self.sysid))
        if name == "target_component" and self.rng.random() < 0.8:
            return self.rng.choice((0, 1))
        if name == "command" and self.commands and self.rng.random() < 0.7:
            return self.rng.choice(self.commands)
        return self._float() if ftype in ("float", "double") else self._int(ftype)

    # --- messages and frames ------------------------------------------------------------------
    def message(self, cls=None):
        if cls is None:
            pool = self.favoured if self.favoured and self.rng.random() < 0.6 else self.classes
            cls = self.rng.choice(pool)
        lengths = dict(zip(cls.ordered_fieldnames, cls.array_lengths))
        args = [self._value(f, t, lengths.get(f, 0)) for f, t in zip(cls.fieldnames, cls.fieldtypes)]
        return cls(*args)

    def frame(self, msg=None) -> bytes:
        """A packed frame (MAVLink 2, or 1 a tenth of the time), from a random source system a tenth of it."""
        msg = msg if msg is not None else self.message()
        enc = self.encoder
        enc.srcSystem = 255 if self.rng.random() < 0.9 else self.rng.randint(0, 255)
        enc.srcComponent = self.rng.choice((190, 0, 1, 191, 250))
        enc.seq = (enc.seq + 1) % 256
        v1 = self.rng.random() < 0.1 and msg.id < 256
        try:
            return bytes(msg.pack(enc, force_mavlink1=v1))
        except Exception:  # noqa: BLE001 - no MAVLink 1 form (payload over 255 bytes): send it as MAVLink 2
            return bytes(msg.pack(enc))

    def mutate(self, frame: bytes) -> bytes:
        """A valid frame bitten: bytes flipped, cut, repeated, inserted or glued to another."""
        b = bytearray(frame)
        for _ in range(self.rng.randint(1, 4)):
            op = self.rng.randrange(6)
            if op == 0 and b:
                b[self.rng.randrange(len(b))] ^= 1 << self.rng.randrange(8)
            elif op == 1 and b:
                del b[self.rng.randrange(len(b)):]
            elif op == 2:
                b[self.rng.randrange(len(b) + 1):0] = bytes([self.rng.choice((0xFD, 0xFE, 0x00, 0xFF))])
            elif op == 3 and b:
                i = self.rng.randrange(len(b))
                b[i] = self.rng.randrange(256)
            elif op == 4:
                b += self.frame()
            else:
                b = b[:1] + bytes(self.rng.randrange(256) for _ in range(self.rng.randint(0, 30))) + b[1:]
        return bytes(b)

    def datagram(self) -> bytes:
        """What a fuzzing sender puts on the wire: mostly whole fuzzed frames, some mutated, some noise."""
        r = self.rng.random()
        if r < 0.7:
            return self.frame()
        if r < 0.95:
            return self.mutate(self.frame())
        return bytes(self.rng.randrange(256) for _ in range(self.rng.randint(0, 300)))


# --- a lockstep fuzz run: what the suite asserts and tools/fuzz.py prints -----------------------------------

def _stored(storage):
    return dict(storage.values), repr(storage.missions), storage.signing_key


def _finite(h) -> bool:
    fw = h.firmware
    e, t = fw.est, fw.targets
    values = [*h.vehicle.state, e.x, e.y, e.z, e.vx, e.vy, e.vz, e.roll, e.pitch, e.yaw, *t.pos_ned, t.yaw]
    return all(math.isfinite(v) for v in values)


def unexplained_change(before, after, sent, replies) -> str | None:
    """Why a stored change is not the acknowledged effect of a message sent in the same tick (None: it is).
    ``sent``: that tick's messages and the previous tick's (a PARAM_SET of RALLY_TOTAL resizes the rally points
    when the firmware next applies its parameters)."""
    params0, missions0, key0 = before
    params1, missions1, key1 = after
    names = {k for k in set(params0) | set(params1) if params0.get(k) != params1.get(k)}
    set_names = {m.param_id for m in sent if m.get_type() == "PARAM_SET"}
    if any(m.get_type().startswith("MISSION_") for m in sent):      # a plan's upload or clear sets its total
        set_names |= {"RALLY_TOTAL", "FENCE_TOTAL"}
    echoes = {(m.param_id, m.param_value) for m in replies if m.get_type() == "PARAM_VALUE"}
    for name in sorted(names):
        if name not in set_names:
            return f"{name} changed on disk without a PARAM_SET"
        if name in params1 and (name, to_float32(float(params1[name]))) not in echoes:   # (as it travels)
            return f"{name} saved as {params1[name]} without its echo"
    totals_set = {"RALLY_TOTAL", "FENCE_TOTAL"} & {m.param_id for m in sent if m.get_type() == "PARAM_SET"}
    if missions0 != missions1 and not totals_set and not any(
            m.get_type() == "MISSION_ACK" and m.type == mavlink.MAV_MISSION_ACCEPTED for m in replies):
        return "missions changed without an ACCEPTED MISSION_ACK (or a PARAM_SET of RALLY_TOTAL, FENCE_TOTAL)"
    key_of = lambda stored: stored[0] if stored else None       # noqa: E731 - the timestamp is saved every 30 s
    if key_of(key0) != key_of(key1) and not any(m.get_type() == "SETUP_SIGNING" for m in sent):
        return "signing key changed without a SETUP_SIGNING"
    return None


@dataclass
class FuzzReport:
    frames: int = 0
    messages: int = 0                   # good frames the sender's bytes held (before any refusal)
    replies: int = 0
    stored_changes: int = 0             # acknowledged changes to what is stored
    problems: list[str] = field(default_factory=list)
    internal_errors: int = 0
    build_errors: int = 0
    sim_s: float = 0.0
    heartbeats: int = 0
    wall_s: float = 0.0


def fuzz_lockstep(seed: int, frames: int, fly: bool = True, max_problems: int = 20) -> FuzzReport:
    """``frames`` fuzzed datagrams, one a loop tick, into a vehicle flying at 10 m (or on the ground)."""
    from autopilot.hal import Link, MemoryLogStore, MemoryStorage
    from autopilot.mavlink.codec import FrameDecoder
    from autopilot.mavlink.commands import COMMANDS
    from autopilot.mavlink.gcs import HANDLERS
    from sitl.app.harness import Harness

    t0 = time.perf_counter()
    storage = MemoryStorage()
    h = Harness(storage=storage, unix_epoch_us=int(time.time() * 1e6), log_store=MemoryLogStore(max_logs=5))
    fw = h.firmware
    link = Link("fuzz")
    link.signing_exempt = True          # a random SETUP_SIGNING must not shut the fuzzer out
    fw.gcs.add_link(link)
    parser = mavlink.MAVLink(None)
    parser.robust_parsing = True
    if fly:
        enc = mavlink.MAVLink(None, srcSystem=255, srcComponent=190)
        for cmd, p7 in ((mavlink.MAV_CMD_COMPONENT_ARM_DISARM, 0), (mavlink.MAV_CMD_NAV_TAKEOFF, 10)):
            link.deliver(mavlink.MAVLink_command_long_message(1, 1, cmd, 0, 1 if p7 == 0 else 0, 0, 0, 0, 0, 0,
                                                              p7).pack(enc))
        h.run_for(6.0)
        link.drain()
    fz = Fuzzer(seed, sysid=fw.sysid, commands=COMMANDS, param_names=fw.params.names(), favour=HANDLERS)
    decoder = FrameDecoder()
    report = FuzzReport()
    start_us = h.time_us
    periods = 0
    previous: list = []
    for i in range(frames):
        data = fz.datagram()
        decoder.clear()
        decoder.feed(data)
        sent = []
        while (got := decoder.next()) is not None:
            sent.append(got[0])
        before = _stored(storage)
        recent, previous = previous + sent, sent
        link.deliver(data)
        periods += h.advance(4)         # its period, and the quiet ones after it in the flight core
        replies = [m for out in link.drain() for m in (parser.parse_buffer(out) or [])]
        report.frames += 1
        report.messages += len(sent)
        report.replies += len(replies)
        report.heartbeats += sum(1 for m in replies if m.get_type() == "HEARTBEAT")
        after = _stored(storage)
        if after != before:
            report.stored_changes += 1
            why = unexplained_change(before, after, recent, replies)
            if why:
                report.problems.append(f"frame {i}: {why} ({[m.get_type() for m in sent]})")
        if i % 25 == 0 and not _finite(h):
            report.problems.append(f"frame {i}: state not finite after {[str(m) for m in sent]}")
        if len(report.problems) >= max_problems:
            break
    if h.time_us - start_us != periods * h.period_us or periods < report.frames:
        report.problems.append("the loop did not advance a period or more a frame")
    report.internal_errors, report.build_errors = fw.gcs.internal_errors, fw.gcs.build_errors
    report.sim_s = (h.time_us - start_us) / 1e6
    report.wall_s = time.perf_counter() - t0
    return report
