"""Heartbeat microservice: ours is sent by the GCS loop at 1 Hz (and at once after
arming, disarming or a mode change); theirs tells us a ground station is there."""

from __future__ import annotations


def handle_HEARTBEAT(ctx, msg) -> list:
    """A peer's heartbeat: nothing to answer (the peer is recorded by the dispatcher)."""
    return []


HANDLERS = {"HEARTBEAT": handle_HEARTBEAT}
