"""pymavlink's generated dialect as the codec, and the constants we use from it."""

from __future__ import annotations

from pymavlink.dialects.v20 import ardupilotmega as mavlink

COMPONENT_ID = mavlink.MAV_COMP_ID_AUTOPILOT1   # 1

MAV_RESULT_ACCEPTED = mavlink.MAV_RESULT_ACCEPTED
MAV_RESULT_TEMPORARILY_REJECTED = mavlink.MAV_RESULT_TEMPORARILY_REJECTED
MAV_RESULT_DENIED = mavlink.MAV_RESULT_DENIED
MAV_RESULT_UNSUPPORTED = mavlink.MAV_RESULT_UNSUPPORTED
MAV_RESULT_FAILED = mavlink.MAV_RESULT_FAILED


def message_id(name: str) -> int | None:
    return getattr(mavlink, "MAVLINK_MSG_ID_" + name, None)


def message_name(msgid: int) -> str | None:
    cls = mavlink.mavlink_map.get(msgid)
    return cls.msgname if cls is not None else None


def new_parser() -> mavlink.MAVLink:
    """A decoder for one link: MAVLink 1 and 2, bad bytes skipped rather than raised."""
    parser = mavlink.MAVLink(None)
    parser.robust_parsing = True
    return parser


class _Writer:
    __slots__ = ("write",)

    def __init__(self, write):
        self.write = write


def new_encoder(sysid: int, write) -> mavlink.MAVLink:
    """An encoder whose ``send(msg)`` packs MAVLink 2 from the first packet and calls ``write(bytes)``."""
    return mavlink.MAVLink(_Writer(write), srcSystem=sysid, srcComponent=COMPONENT_ID)


def encode_text(text: str, size: int) -> bytes:
    return text.encode("ascii", "replace")[:size]


def decode_text(raw) -> str:
    if isinstance(raw, (bytes, bytearray)):
        raw = raw.decode("ascii", "replace")
    return raw.split("\x00", 1)[0]
