"""MAVLink 2 frames packed from flat arrays, by functions that run as plain Python and compiled inside the
flight core: the streamed messages of :mod:`autopilot.mavlink.streamed` are written there, period by
period, without a Python round.

The layouts are pymavlink's, never typed by hand: :func:`message_table` reads each message class of the
dialect -- its id, CRC extra, fields in declaration order (the constructor's), their types, array lengths
and wire order (``unpacker.format``, ``orders``) -- into two integer tables: a row per message
(:data:`M_*` columns) and a row per field (:data:`FD_*` columns: type code, count, byte offset in the
payload).  A message's values come as float64 in declaration order, arrays flattened; :func:`pack_frame`
writes the frame pymavlink's ``pack`` makes of them -- payload by wire order, trailing zeros stripped (one
byte kept), the header, the X.25 checksum with the CRC extra -- or, for a signed link, with the signed flag
set and room left for the 13-byte signature, which the link layer fills in after the run
(:mod:`autopilot.mavlink.signing`).  ``tests/test_wire.py`` checks the bytes against pymavlink's, message by
message.
"""

from __future__ import annotations

import re
from typing import Any

import numpy as np

from autopilot.layout import Layout
from autopilot.mavlink.codec import mavlink

STX_V2 = 0xFD
HEADER_LEN = 10                  # STX, len, incompat, compat, seq, sysid, compid, msgid (3)
CHECKSUM_LEN = 2
SIGNATURE_LEN = 13
SIGNED = 0x01                    # MAVLINK_IFLAG_SIGNED
MAX_PAYLOAD = 255
MAX_FRAME = HEADER_LEN + MAX_PAYLOAD + CHECKSUM_LEN + SIGNATURE_LEN

#: field type codes (the struct format characters pymavlink uses)
T_U8, T_I8, T_U16, T_I16, T_U32, T_I32, T_U64, T_I64, T_F32, T_F64, T_CHAR = range(11)
_CODES = {"B": (T_U8, 1), "b": (T_I8, 1), "H": (T_U16, 2), "h": (T_I16, 2), "I": (T_U32, 4), "i": (T_I32, 4),
          "Q": (T_U64, 8), "q": (T_I64, 8), "f": (T_F32, 4), "d": (T_F64, 8), "s": (T_CHAR, 1), "c": (T_CHAR, 1)}

#: a message's row of the message table
MESSAGE_ROW = Layout("a row of the message table")
M_ID, M_CRC_EXTRA, M_FIELD0, M_FIELDS, M_VALUES, M_PAYLOAD = MESSAGE_ROW.fields_of(
    "M_ID", "M_CRC_EXTRA", "M_FIELD0", "M_FIELDS", "M_VALUES", "M_PAYLOAD")   # first field's row, counts, size
#: a field's row of the field table
FIELD_ROW = Layout("a row of the field table")
FD_TYPE, FD_COUNT, FD_OFFSET = FIELD_ROW.fields_of("FD_TYPE", "FD_COUNT", "FD_OFFSET")


def message_class(name: str) -> Any:
    """pymavlink's class of message ``name`` (its dialect's)."""
    return getattr(mavlink, f"MAVLink_{name.lower()}_message")


def message_table(names: tuple[str, ...]) -> tuple[np.ndarray, np.ndarray]:
    """(messages, fields): the message table (a row of :data:`MESSAGE_ROW` per name, in order) and the field
    table (a row of :data:`FIELD_ROW` per field of each, in declaration order), from pymavlink's classes."""
    messages = np.zeros((len(names), MESSAGE_ROW.size), dtype=np.int64)
    rows: list[list[int]] = []
    for m, name in enumerate(names):
        cls = message_class(name)
        codes = re.findall(r"(\d*)([a-zA-Z])", cls.unpacker.format)      # wire order
        wire = []
        offset = 0
        for count_text, char in codes:
            code, size = _CODES[char]
            count = int(count_text or 1)
            wire.append((code, count, offset))
            offset += size * count
        if offset != cls.unpacker.size:
            raise ValueError(f"{name}: the wire layout read from pymavlink does not add up")
        orders = list(cls.orders)          # declaration index -> wire index
        first = len(rows)
        values = 0
        for i in range(len(cls.fieldnames)):
            code, count, at = wire[orders[i]]
            if code == T_CHAR:
                raise ValueError(f"{name}: character fields are not packed in the flight core")
            rows.append([code, count, at])
            values += count
        messages[m, M_ID] = cls.id
        messages[m, M_CRC_EXTRA] = cls.crc_extra
        messages[m, M_FIELD0] = first
        messages[m, M_FIELDS] = len(cls.fieldnames)
        messages[m, M_VALUES] = values
        messages[m, M_PAYLOAD] = offset
    fields = np.array(rows, dtype=np.int64).reshape(-1, FIELD_ROW.size)
    return messages, fields


def crc_accumulate(b: int, crc: int) -> int:
    """One byte into MAVLink's X.25 (CRC-16/MCRF4XX) checksum."""
    tmp = (b ^ (crc & 0xFF)) & 0xFF
    tmp = (tmp ^ (tmp << 4)) & 0xFF
    return ((crc >> 8) ^ (tmp << 8) ^ (tmp << 3) ^ (tmp >> 4)) & 0xFFFF


def _put_int(out: Any, at: int, value: int, size: int) -> None:
    """``value`` as ``size`` little-endian bytes (two's complement) from ``out[at]``."""
    for k in range(size):
        out[at + k] = (value >> (8 * k)) & 0xFF


def pack_frame(out: Any, pos: int, messages: Any, fields: Any, m: int, values: Any, seq: int, sysid: int,
               compid: int, signed: bool, scratch32: Any, bytes32: Any, scratch64: Any, bytes64: Any) -> int:
    """Message ``m`` of the tables (its values in ``values``) as a MAVLink 2 frame from ``out[pos]``; returns
    where the frame ends (with the signature's 13 bytes left zero on a signed link).  ``scratch32`` /
    ``bytes32``: a float32 array of one value and its bytes (a view), ``scratch64`` / ``bytes64`` the same for
    float64 -- how a float becomes its IEEE bytes, alike in Python and compiled."""
    payload = pos + HEADER_LEN
    size = int(messages[m, M_PAYLOAD])
    for k in range(size):
        out[payload + k] = 0
    v = 0
    first = int(messages[m, M_FIELD0])
    for i in range(int(messages[m, M_FIELDS])):
        row = first + i
        code, count, at = int(fields[row, FD_TYPE]), int(fields[row, FD_COUNT]), int(fields[row, FD_OFFSET])
        for c in range(count):
            x = values[v]
            v += 1
            if code == T_F32:
                scratch32[0] = x
                for k in range(4):
                    out[payload + at + 4 * c + k] = bytes32[k]
            elif code == T_F64:
                scratch64[0] = x
                for k in range(8):
                    out[payload + at + 8 * c + k] = bytes64[k]
            elif code == T_U8 or code == T_I8:
                _put_int(out, payload + at + c, int(x), 1)
            elif code == T_U16 or code == T_I16:
                _put_int(out, payload + at + 2 * c, int(x), 2)
            elif code == T_U32 or code == T_I32:
                _put_int(out, payload + at + 4 * c, int(x), 4)
            else:
                _put_int(out, payload + at + 8 * c, int(x), 8)
    length = size
    while length > 1 and out[payload + length - 1] == 0:     # MAVLink 2 drops trailing zeros (keeps one byte)
        length -= 1
    msgid = int(messages[m, M_ID])
    out[pos] = STX_V2
    out[pos + 1] = length
    out[pos + 2] = SIGNED if signed else 0
    out[pos + 3] = 0
    out[pos + 4] = seq
    out[pos + 5] = sysid
    out[pos + 6] = compid
    out[pos + 7] = msgid & 0xFF
    out[pos + 8] = (msgid >> 8) & 0xFF
    out[pos + 9] = (msgid >> 16) & 0xFF
    crc = 0xFFFF
    end = payload + length
    for k in range(pos + 1, end):
        crc = crc_accumulate(int(out[k]), crc)
    crc = crc_accumulate(int(messages[m, M_CRC_EXTRA]), crc)
    out[end] = crc & 0xFF
    out[end + 1] = crc >> 8
    end += CHECKSUM_LEN
    if signed:
        for k in range(SIGNATURE_LEN):
            out[end + k] = 0
        end += SIGNATURE_LEN
    return end


#: the functions of this module compiled into the flight core, callees before callers
COMPILED = (crc_accumulate, _put_int, pack_frame)


class Scratch:
    """The float scratch arrays :func:`pack_frame` converts through."""

    def __init__(self) -> None:
        self.f32 = np.zeros(1, dtype=np.float32)
        self.b32 = self.f32.view(np.uint8)
        self.f64 = np.zeros(1, dtype=np.float64)
        self.b64 = self.f64.view(np.uint8)
