"""MAVLink FTP: not provided.  Every request is answered at once with a NAK, so
that clients (MAVProxy's parameter download tries ``@PARAM/param.pck`` first)
fall back to the parameter protocol instead of waiting for a timeout."""

from __future__ import annotations

import struct

from autopilot.mavlink.codec import mavlink

OP_NAK = 129
ERR_FAIL = 1
ERR_UNKNOWN_COMMAND = 7
ERR_FILE_NOT_FOUND = 10
_OPEN_OPS = {4, 6, 11}          # OpenFileRO, CreateFile, OpenFileWO: the file does not exist here
_HEADER = struct.Struct("<HBBBBBBI")


def nak_payload(request: bytes) -> list[int]:
    seq, session, opcode, _size, _req, _burst, _pad, offset = _HEADER.unpack_from(bytes(request).ljust(12, b"\0"))
    error = ERR_FILE_NOT_FOUND if opcode in _OPEN_OPS else ERR_UNKNOWN_COMMAND if opcode else ERR_FAIL
    header = _HEADER.pack((seq + 1) & 0xFFFF, session, OP_NAK, 1, opcode, 0, 0, 0)
    return list(header + bytes([error])) + [0] * (251 - 13)


def handle_FILE_TRANSFER_PROTOCOL(ctx, msg) -> list:
    if msg.target_network not in (0,):
        return []
    payload = nak_payload(bytes(msg.payload))
    return [mavlink.MAVLink_file_transfer_protocol_message(0, msg.get_srcSystem(), msg.get_srcComponent(), payload)]


HANDLERS = {"FILE_TRANSFER_PROTOCOL": handle_FILE_TRANSFER_PROTOCOL}
