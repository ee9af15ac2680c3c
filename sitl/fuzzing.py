"""Fuzzed MAVLink for the fuzz suite and ``tools/fuzz.py``: every message of the dialect with random and
extreme field values, and mutated valid frames, from a seeded generator (same seed, same frames).

Values are chosen to hurt: each integer field its type's minimum, maximum, 0 or a random value; each
float NaN, +-inf, +-1e30, 0, a small whole number or a random one; strings random bytes, real
parameter names or nothing; targets mostly this vehicle, so that the handlers are reached; commands and
parameter names mostly ones the vehicle knows, so that their validation is what gets tested.
"""

from __future__ import annotations

import random

from pymavlink.dialects.v20 import ardupilotmega as mavlink

_INT_RANGES = {
    "uint8_t": (0, 255), "int8_t": (-128, 127), "uint16_t": (0, 65535), "int16_t": (-32768, 32767),
    "uint32_t": (0, 2**32 - 1), "int32_t": (-2**31, 2**31 - 1), "uint64_t": (0, 2**64 - 1),
    "int64_t": (-2**63, 2**63 - 1),
}
_FLOATS = (float("nan"), float("inf"), float("-inf"), 1e30, -1e30, 3.4e38, 0.0, -0.0, 1e-30)
MESSAGE_CLASSES = sorted(mavlink.mavlink_map.values(), key=lambda c: c.id)


class Fuzzer:
    def __init__(self, seed: int, sysid: int = 1, commands=(), param_names=(), exclude=()):
        self.rng = random.Random(seed)
        self.sysid = sysid
        self.commands = sorted(commands)
        self.param_names = sorted(param_names)
        self.classes = [c for c in MESSAGE_CLASSES if c.msgname not in set(exclude)]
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
        if name in ("target_system", "target") and self.rng.random() < 0.8:
            return self.rng.choice((0, self.sysid))
        if name == "target_component" and self.rng.random() < 0.8:
            return self.rng.choice((0, 1))
        if name == "command" and self.commands and self.rng.random() < 0.7:
            return self.rng.choice(self.commands)
        one = self._float if ftype in ("float", "double") else (lambda: self._int(ftype))
        if length:
            return [one() for _ in range(length)]
        return one()

    # --- messages and frames ------------------------------------------------------------------
    def message(self, cls=None):
        cls = cls or self.rng.choice(self.classes)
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
        return bytes(msg.pack(enc, force_mavlink1=v1))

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
