"""Heartbeat microservice: ours is sent by the GCS loop at 1 Hz (and at once after
arming, disarming or a mode change); theirs tells us a ground station is there."""

from __future__ import annotations

from autopilot.mavlink.codec import Message
from autopilot.mavlink.context import Context


def handle_HEARTBEAT(ctx: Context, msg: Message) -> list[Message]:
    """A peer's heartbeat: nothing to answer (the peer is recorded by the dispatcher)."""
    return []


HANDLERS = {"HEARTBEAT": handle_HEARTBEAT}
