"""TIMESYNC microservice: answer a request (tc1 == 0) with our clock in nanoseconds."""

from __future__ import annotations

from autopilot.mavlink.codec import Message, mavlink
from autopilot.mavlink.context import Context


def handle_TIMESYNC(ctx: Context, msg: Message) -> list[Message]:
    if msg.tc1 != 0:
        return []                                  # a reply to someone else's request
    now_ns = ctx.fw.time_us * 1000
    return [mavlink.MAVLink_timesync_message(now_ns, msg.ts1)]


HANDLERS = {"TIMESYNC": handle_TIMESYNC}
