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

from typing import Any

import numpy as np

from autopilot.fields import FIELD_ROW, T_CHAR, pack_values, struct_fields
from autopilot.layout import Layout
from autopilot.mavlink.codec import mavlink

STX_V2 = 0xFD
HEADER_LEN = 10                  # STX, len, incompat, compat, seq, sysid, compid, msgid (3)
CHECKSUM_LEN = 2
SIGNATURE_LEN = 13
SIGNED = 0x01                    # MAVLINK_IFLAG_SIGNED
MAX_PAYLOAD = 255
MAX_FRAME = HEADER_LEN + MAX_PAYLOAD + CHECKSUM_LEN + SIGNATURE_LEN

#: a message's row of the message table
MESSAGE_ROW = Layout("a row of the message table")
M_ID, M_CRC_EXTRA, M_FIELD0, M_FIELDS, M_VALUES, M_PAYLOAD = MESSAGE_ROW.fields_of(
    "M_ID", "M_CRC_EXTRA", "M_FIELD0", "M_FIELDS", "M_VALUES", "M_PAYLOAD")   # first field's row, counts, size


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
        wire, offset = struct_fields(cls.unpacker.format)      # wire order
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
    pack_values(out, payload, fields, int(messages[m, M_FIELD0]), int(messages[m, M_FIELDS]), values, scratch32,
                bytes32, scratch64, bytes64)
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
COMPILED = (crc_accumulate, pack_frame)
