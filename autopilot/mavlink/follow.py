"""What other vehicles say of themselves, for FOLLOW: GLOBAL_POSITION_INT and FOLLOW_TARGET from any system
but ours go to AP_Follow (:class:`autopilot.follow.FollowTarget`), which keeps the lead's (Copter's
GCS_MAVLINK handles both for AP::follow()).  Nothing is answered."""

from __future__ import annotations

from autopilot.mavlink.codec import Message
from autopilot.mavlink.context import Context


def handle_GLOBAL_POSITION_INT(ctx: Context, msg: Message) -> list[Message]:
    ctx.fw.follow.global_position(ctx.fw, msg.get_srcSystem(), msg.lat, msg.lon, msg.alt, msg.relative_alt,
                                  (msg.vx, msg.vy, msg.vz), msg.hdg)
    return []


def handle_FOLLOW_TARGET(ctx: Context, msg: Message) -> list[Message]:
    values = (msg.alt, *msg.vel, *msg.attitude_q)
    if not all(v == v and abs(v) != float("inf") for v in values):
        return []                       # a NaN or infinite field: ignored, the lead's last state kept
    ctx.fw.follow.follow_target(ctx.fw, msg.get_srcSystem(), msg.lat, msg.lon, msg.alt, msg.est_capabilities,
                                msg.vel, msg.attitude_q)
    return []


HANDLERS = {
    "GLOBAL_POSITION_INT": handle_GLOBAL_POSITION_INT,
    "FOLLOW_TARGET": handle_FOLLOW_TARGET,
}
