"""pymavlink's generated dialect as the codec, and the constants we use from it."""

from __future__ import annotations

import math
import struct
from collections.abc import Callable
from typing import Any, TypeAlias

from pymavlink.dialects.v20 import ardupilotmega as mavlink

__all__ = ["mavlink"]           # the dialect, for the other modules of the link layer (re-exported)

# pymavlink ships no type information: the constants we use are typed here
COMPONENT_ID: int = mavlink.MAV_COMP_ID_AUTOPILOT1   # 1

MAV_RESULT_ACCEPTED: int = mavlink.MAV_RESULT_ACCEPTED
MAV_RESULT_TEMPORARILY_REJECTED: int = mavlink.MAV_RESULT_TEMPORARILY_REJECTED
MAV_RESULT_DENIED: int = mavlink.MAV_RESULT_DENIED
MAV_RESULT_UNSUPPORTED: int = mavlink.MAV_RESULT_UNSUPPORTED
MAV_RESULT_FAILED: int = mavlink.MAV_RESULT_FAILED


#: a decoded MAVLink message of the dialect, pymavlink's MAVLink_message (which ships no type information:
#: this names it for the signatures)
Message: TypeAlias = Any
#: who sent a message: (system id, component id)
Sender = tuple[int, int]


def message_id(name: str) -> int | None:
    return getattr(mavlink, "MAVLINK_MSG_ID_" + name, None)


def known_message_id(name: str) -> int:
    """The id of a message of the dialect (a name this code spells: ValueError if the dialect has none)."""
    msgid = message_id(name)
    if msgid is None:
        raise ValueError(f"no MAVLink message {name}")
    return msgid



STX_V1, STX_V2 = mavlink.PROTOCOL_MARKER_V1, mavlink.PROTOCOL_MARKER_V2      # 0xFE, 0xFD
SIGNED = mavlink.MAVLINK_IFLAG_SIGNED
SIGNATURE_LEN = mavlink.MAVLINK_SIGNATURE_BLOCK_LEN                           # 13


class FrameDecoder:
    """MAVLink 1 and 2 frames out of bytes, resynchronising one byte at a time.

    pymavlink's ``parse_buffer`` drops a whole frame's worth of bytes when a frame fails its CRC, so one
    stray STX byte on a TCP stream swallows the start of the real packet behind it.  Here a candidate
    frame that does not check out costs its first byte only: the search for the next STX restarts one byte
    on.  A frame is accepted only when its message id is known (the CRC needs its CRC_EXTRA) and its CRC
    matches; pymavlink's own decoder unpacks the fields.  ``next()`` yields ``(message, frame bytes)``
    one at a time, so a caller with a budget leaves the rest buffered.  The buffer never holds more than
    what was fed since the last complete frame plus one frame.
    """

    def __init__(self) -> None:
        self._mav = mavlink.MAVLink(None)       # signing is checked by the channel, on the frame bytes
        self._buf = bytearray()
        self.bad_bytes = 0                      # bytes skipped while resynchronising
        self.bad_frames = 0                     # candidate frames that failed their checks

    def feed(self, data: bytes) -> None:
        self._buf += data

    def clear(self) -> None:
        """Forget what is buffered (a datagram's incomplete tail), counting it as bad bytes."""
        if self._buf:
            self.bad_bytes += len(self._buf)
            self._buf = bytearray()

    @property
    def buffered(self) -> int:
        return len(self._buf)

    def peek_id(self) -> int | None:
        """The message id of the next frame's header, whole or not yet (None: no header buffered); nothing is
        consumed, nothing checked -- :meth:`next` decides whether it is a frame."""
        buf = self._buf
        start = _find_stx(buf)
        if start < 0:
            return None
        if buf[start] == STX_V2:
            return buf[start + 7] | buf[start + 8] << 8 | buf[start + 9] << 16 if len(buf) >= start + 10 else None
        return buf[start + 5] if len(buf) >= start + 6 else None

    def next(self) -> tuple[Message, bytes] | None:
        """The next good ``(message, frame)``, or None when no complete frame is buffered."""
        buf = self._buf
        while buf:
            start = _find_stx(buf)
            if start < 0:
                self.bad_bytes += len(buf)
                buf.clear()
                return None
            if start:
                self.bad_bytes += start
                del buf[:start]
            if len(buf) < 3:
                return None
            if buf[0] == STX_V2:
                if buf[2] & ~SIGNED:                # an incompatibility flag we do not know: not a frame
                    self._skip(buf)
                    continue
                size = 12 + buf[1] + (SIGNATURE_LEN if buf[2] & SIGNED else 0)
            else:
                size = 8 + buf[1]
            if len(buf) < size:
                return None
            frame = bytes(buf[:size])
            msgid = buf[7] | buf[8] << 8 | buf[9] << 16 if buf[0] == STX_V2 else -1
            fast = _FAST.get(msgid)
            try:
                msg = fast(frame) if fast is not None else None
                if msg is None:            # (not one of them, or not a frame the fast way reads: pymavlink decides)
                    msg = self._mav.decode(bytearray(frame))
            except Exception:  # noqa: BLE001 - CRC, length, payload: any failure means not a frame here
                msg = None
            if msg is None or isinstance(msg, mavlink.MAVLink_unknown) or msg.get_type() == "BAD_DATA":
                self._skip(buf)
                continue
            del buf[:size]
            return msg, frame
        return None

    def _skip(self, buf: bytearray) -> None:
        self.bad_frames += 1
        self.bad_bytes += 1
        del buf[:1]


def _fast_decoder(cls: Any) -> Callable[[bytes], Message | None]:
    """A decoder of MAVLink 2 frames of message class ``cls`` (scalar fields only) that gives what pymavlink's
    ``decode`` gives -- the message, its header, payload, CRC and signature flag -- at a third of its cost: the
    messages a ground station streams at the vehicle (setpoints, RC overrides) are decoded between the flight
    core's runs.  None when it does not read the frame (its CRC, its length): pymavlink's decode then decides."""
    size, crc_extra, orders = cls.unpacker.size, cls.crc_extra, list(cls.orders)
    unpack = cls.unpacker.unpack
    header = mavlink.MAVLink_header
    extra = _BYTE[crc_extra]
    crc16 = _MCRF4XX
    assert crc16 is not None, "the fast decoders need pymavlink's fast CRC"

    def decode(frame: bytes) -> Message | None:
        mlen, incompat = frame[1], frame[2]
        signed = incompat & SIGNED
        end = 10 + mlen
        if len(frame) != end + 2 + (SIGNATURE_LEN if signed else 0) or mlen > size:
            return None
        if crc16(frame[1:end] + extra, 0xFFFF) != frame[end] | frame[end + 1] << 8:
            return None
        payload = frame[10:end]
        t = unpack(payload + bytes(size - mlen))
        m = cls(*[t[i] for i in orders])
        m._signed = False          # (the channel checks signatures on the frame: Signing.accept)
        m._msgbuf = bytearray(frame)
        m._payload = bytearray(frame[6:end])     # (as pymavlink's decode slices it: from byte 6, a v1 header's length)
        m._crc = frame[end] | frame[end + 1] << 8
        m._header = header(frame[7] | frame[8] << 8 | frame[9] << 16, incompat, frame[3], mlen, frame[4], frame[5],
                           frame[6])
        return m
    return decode


def _find_stx(buf: bytearray) -> int:
    a, b = buf.find(STX_V2), buf.find(STX_V1)
    if a < 0:
        return b
    return a if b < 0 else min(a, b)


class _Writer:
    __slots__ = ("write",)

    def __init__(self, write: Callable[[bytes], None]):
        self.write = write


_MCRF4XX = getattr(mavlink, "mcrf4xx", None)      # pymavlink's fast CRC (fastcrc), when installed


def resequenced(packet: bytes, seq: int, crc_extra: int) -> bytes | None:
    """An unsigned MAVLink 2 ``packet`` as the same sender would have packed it with sequence number
    ``seq``: the byte replaced and the checksum made anew -- the bytes ``pack`` gives, for a fraction of
    its cost (a message due on several channels is packed once).  None when it cannot (MAVLink 1, a
    signed packet, no fast CRC): pack it then."""
    if _MCRF4XX is None or packet[0] != mavlink.PROTOCOL_MARKER_V2 or packet[2] & mavlink.MAVLINK_IFLAG_SIGNED:
        return None
    body = packet[1:4] + _BYTE[seq] + packet[5:-2]
    crc = _MCRF4XX(body + _BYTE[crc_extra], 0xFFFF)
    return b"\xfd" + body + _CRC.pack(crc)


_HEADER_V2 = struct.Struct("<BBBBBBBHB")
_CRC = struct.Struct("<H")
_BYTE = [bytes((i,)) for i in range(256)]
_PAYLOAD: list[bytes] = [b""]         # (where _keep_payload leaves the payload the message's pack made)


def _keep_payload(mav: mavlink.MAVLink, crc_extra: int, payload: bytes, force_mavlink1: bool = False) -> bytes:
    """Stands in for a message's ``_pack``: keeps the payload its ``pack`` made (the frame is made here)."""
    _PAYLOAD[0] = payload
    return b""


#: message id -> its fast decoder: the messages with scalar fields only that a ground station streams at the
#: vehicle (the rest go through pymavlink's own decode)
_FAST: dict[int, Callable[[bytes], Message | None]] = {} if _MCRF4XX is None else {
    int(getattr(mavlink, f"MAVLINK_MSG_ID_{name}")): _fast_decoder(getattr(mavlink, f"MAVLink_{name.lower()}_message"))
    for name in ("SET_POSITION_TARGET_LOCAL_NED", "SET_POSITION_TARGET_GLOBAL_INT", "RC_CHANNELS_OVERRIDE",
                 "MANUAL_CONTROL", "HEARTBEAT")}


def pack_unsigned(msg: Message, mav: mavlink.MAVLink) -> bytes:
    """``msg.pack(mav)`` of an unsigned MAVLink 2 encoder, the same bytes at under half the cost: the
    message's own ``pack`` makes the payload (and raises for a field that does not fit), the frame is
    put together here (pymavlink's ``_pack`` builds objects and a CRC accumulator for every packet)."""
    if _MCRF4XX is None or mav.signing.sign_outgoing:
        return bytes(msg.pack(mav))
    msg._pack = _keep_payload
    try:
        msg.pack(mav)
    finally:
        del msg._pack
    raw = _PAYLOAD[0]
    payload = raw.rstrip(b"\0") or raw[:1]        # MAVLink 2 drops trailing zeros, keeps one byte
    msgid = msg.get_msgId()        # (not msg.id: RAW_IMU, LOG_ENTRY, ... have a field of that name)
    header = _HEADER_V2.pack(mavlink.PROTOCOL_MARKER_V2, len(payload), 0, 0, mav.seq, mav.srcSystem,
                             mav.srcComponent, msgid & 0xFFFF, msgid >> 16)
    body = header[1:] + payload
    return header[:1] + body + _CRC.pack(_MCRF4XX(body + _BYTE[msg.crc_extra], 0xFFFF))


FLOAT32_MAX = 3.4028234663852886e38


def _float32_cast(x: object) -> object:
    if isinstance(x, float) and abs(x) > FLOAT32_MAX and math.isfinite(x):
        return math.copysign(math.inf, x)
    return x


def saturate_floats(msg: Message) -> None:
    """``msg``'s float fields as C's ``(float)`` makes them: a finite double beyond float32 an infinity
    (pymavlink's struct refuses to pack it)."""
    for name, ftype in zip(msg.get_fieldnames(), msg.fieldtypes):
        if ftype == "float":
            v = getattr(msg, name)
            setattr(msg, name, [_float32_cast(x) for x in v] if isinstance(v, list) else _float32_cast(v))


def new_encoder(sysid: int, write: Callable[[bytes], None]) -> mavlink.MAVLink:
    """An encoder whose ``send(msg)`` packs MAVLink 2 from the first packet and calls ``write(bytes)``."""
    return mavlink.MAVLink(_Writer(write), srcSystem=sysid, srcComponent=COMPONENT_ID)


def encode_text(text: str, size: int) -> bytes:
    return text.encode("ascii", "replace")[:size]


def decode_text(raw: str | bytes | bytearray) -> str:
    if isinstance(raw, (bytes, bytearray)):
        raw = raw.decode("ascii", "replace")
    return raw.split("\x00", 1)[0]
