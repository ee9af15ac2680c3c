"""RC input from the ground station: RC_CHANNELS_OVERRIDE and MANUAL_CONTROL (MAVProxy's ``rc``, joysticks)."""

from __future__ import annotations

from autopilot.interfaces import VehicleView
from autopilot.mavlink.codec import Message
from autopilot.mavlink.context import Context

_FIELDS = [f"chan{i}_raw" for i in range(1, 19)]


def _timeout_us(fw: VehicleView) -> int:
    return int(fw.params["RC_OVERRIDE_TIME"] * 1e6)


def handle_RC_CHANNELS_OVERRIDE(ctx: Context, msg: Message) -> list[Message]:
    fw = ctx.fw
    values = [getattr(msg, f, 65535) for f in _FIELDS]
    if msg.get_srcSystem() != fw.params["SYSID_MYGCS"]:
        return []                            # ArduPilot: "Only accept control from our gcs"
    fw.rc.override(values, fw.time_us, _timeout_us(fw))
    return []


def handle_MANUAL_CONTROL(ctx: Context, msg: Message) -> list[Message]:
    fw = ctx.fw
    if msg.target not in (0, fw.sysid) or msg.get_srcSystem() != fw.params["SYSID_MYGCS"]:
        return []
    fw.rc.manual_control(fw.params, msg.x, msg.y, msg.z, msg.r, fw.time_us, _timeout_us(fw))
    return []


HANDLERS = {"RC_CHANNELS_OVERRIDE": handle_RC_CHANNELS_OVERRIDE, "MANUAL_CONTROL": handle_MANUAL_CONTROL}
