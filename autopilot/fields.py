"""The fields of the wire formats the firmware writes (MAVLink messages, DataFlash log records): integers
saturated to their fields, and values packed into bytes by a field table -- one implementation, which the
flight core compiles (the streamed telemetry, the 10 Hz log records)."""

from __future__ import annotations

import math
import re
from typing import Any

import numpy as np

from autopilot.layout import Layout


def saturate(value: float, bits: int, signed: bool = True) -> int:
    """``value`` rounded and saturated to an integer field of ``bits`` bits (a crash's accelerations, a runaway
    speed must reach the field as its limit, never stop the message or the record); NaN gives 0."""
    lo, hi = (-(1 << (bits - 1)), (1 << (bits - 1)) - 1) if signed else (0, (1 << bits) - 1)
    if value != value:
        return 0
    return lo if value <= lo else hi if value >= hi else int(round(value))


# --- packing values into a byte buffer (MAVLink payloads, DataFlash records: alike in Python and compiled) ------
#: field type codes (the struct format characters pymavlink and the log formats use)
T_U8, T_I8, T_U16, T_I16, T_U32, T_I32, T_U64, T_I64, T_F32, T_F64, T_CHAR = range(11)
CODES = {"B": (T_U8, 1), "b": (T_I8, 1), "H": (T_U16, 2), "h": (T_I16, 2), "I": (T_U32, 4), "i": (T_I32, 4),
         "Q": (T_U64, 8), "q": (T_I64, 8), "f": (T_F32, 4), "d": (T_F64, 8), "s": (T_CHAR, 1), "c": (T_CHAR, 1)}
#: a field's row of a field table
FIELD_ROW = Layout("a row of the field table")
FD_TYPE, FD_COUNT, FD_OFFSET = FIELD_ROW.fields_of("FD_TYPE", "FD_COUNT", "FD_OFFSET")
F32_LIMIT = 3.4028235677973366e38       # a finite float at or beyond this rounds to infinity as a float32


def struct_fields(fmt: str) -> tuple[list[tuple[int, int, int]], int]:
    """The fields of a little-endian struct format (``"<Qff4s"``), in order, as (type, count, offset) rows
    of :data:`FIELD_ROW`, and its size in bytes."""
    rows = []
    offset = 0
    for count_text, char in re.findall(r"(\d*)([a-zA-Z])", fmt):
        code, size = CODES[char]
        count = int(count_text or 1)
        rows.append((code, count, offset))
        offset += size * count
    return rows, offset


def put_int(out: Any, at: int, value: int, size: int) -> None:
    """``value`` as ``size`` little-endian bytes (two's complement) from ``out[at]``."""
    for k in range(size):
        out[at + k] = (value >> (8 * k)) & 0xFF


def pack_values(out: Any, at: int, fields: Any, first: int, count: int, values: Any, scratch32: Any, bytes32: Any,
                scratch64: Any, bytes64: Any) -> None:
    """Fields ``first .. first + count - 1`` of the field table, their values in order in ``values`` (arrays
    flattened), into ``out`` from ``at`` (each at its offset).  ``scratch32`` / ``bytes32``: a float32 array of
    one value and its bytes (a view), ``scratch64`` / ``bytes64`` the same for float64 -- how a float becomes
    its IEEE bytes, alike in Python and compiled."""
    v = 0
    for i in range(count):
        row = first + i
        code, n, offset = int(fields[row, FD_TYPE]), int(fields[row, FD_COUNT]), int(fields[row, FD_OFFSET])
        for c in range(n):
            x = values[v]
            v += 1
            if code == T_F32:
                scratch32[0] = x
                for k in range(4):
                    out[at + offset + 4 * c + k] = bytes32[k]
            elif code == T_F64:
                scratch64[0] = x
                for k in range(8):
                    out[at + offset + 8 * c + k] = bytes64[k]
            elif code == T_U8 or code == T_I8:
                put_int(out, at + offset + c, int(x), 1)
            elif code == T_U16 or code == T_I16:
                put_int(out, at + offset + 2 * c, int(x), 2)
            elif code == T_U32 or code == T_I32:
                put_int(out, at + offset + 4 * c, int(x), 4)
            else:
                put_int(out, at + offset + 8 * c, int(x), 8)


def values_fit(fields: Any, first: int, count: int, values: Any) -> bool:
    """Every value of fields ``first .. first + count - 1`` (one value each) fits its field as Python's struct
    packs it: an integer field's a whole number within its range, a float32's no finite number beyond its
    range (infinities and NaN pack as themselves)."""
    for i in range(count):
        code, x = int(fields[first + i, FD_TYPE]), values[i]
        if code == T_F32:
            if x == x and abs(x) >= F32_LIMIT and abs(x) != math.inf:
                return False
        elif code != T_F64:
            if x != x or abs(x) == math.inf or x != math.floor(x):
                return False
            bits = 8 if code <= T_I8 else 16 if code <= T_I16 else 32 if code <= T_I32 else 64
            signed = code == T_I8 or code == T_I16 or code == T_I32 or code == T_I64
            lo = -(2.0 ** (bits - 1)) if signed else 0.0
            hi = 2.0 ** (bits - 1) if signed else 2.0 ** bits
            if x < lo or x >= hi:
                return False
    return True


class Scratch:
    """The float scratch arrays :func:`pack_values` converts through."""

    def __init__(self) -> None:
        self.f32 = np.zeros(1, dtype=np.float32)
        self.b32 = self.f32.view(np.uint8)
        self.f64 = np.zeros(1, dtype=np.float64)
        self.b64 = self.f64.view(np.uint8)


#: the functions of this module compiled into the flight core, callees before callers
COMPILED = (saturate, put_int, pack_values, values_fit)
