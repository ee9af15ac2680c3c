"""Stream-rate requests that are messages rather than commands: REQUEST_DATA_STREAM
(ArduPilot's stream groups, what MAVProxy and DroneKit send)."""

from __future__ import annotations

from autopilot.mavlink.codec import Message
from autopilot.mavlink.context import Context
from autopilot.severity import SEV_WARNING


def handle_REQUEST_DATA_STREAM(ctx: Context, msg: Message) -> list[Message]:
    rate = msg.req_message_rate if msg.start_stop else 0
    if not ctx.channel.streams.set_group_rate(msg.req_stream_id, rate, ctx.fw.time_us):
        ctx.fw.statustext(SEV_WARNING, f"REQUEST_DATA_STREAM: unknown stream {msg.req_stream_id}")
    return []


HANDLERS = {"REQUEST_DATA_STREAM": handle_REQUEST_DATA_STREAM}
