"""Terrain microservice (AP_Terrain's TERRAIN_CHECK -> TERRAIN_REPORT), over flat terrain.

The simulated ground is the plane z = 0 of the local frame: the EKF origin's
altitude everywhere, so every grid is known at once (nothing pending, no
TERRAIN_REQUEST to the ground station).  TERRAIN_REPORT also streams in
EXTRA3, as ArduCopter's MSG_TERRAIN.
"""

from __future__ import annotations

from autopilot.interfaces import VehicleView
from autopilot.mavlink import streamed
from autopilot.mavlink.codec import Message
from autopilot.mavlink.context import Context


def terrain_report(fw: VehicleView, lat_e7: int, lon_e7: int) -> Message:
    """TERRAIN_REPORT for (lat, lon): terrain height AMSL there (the flat ground's everywhere), and the vehicle's
    height above the terrain -- the streamed report (:func:`autopilot.mavlink.streamed.build_values`) of
    the point asked for."""
    msg = streamed.build_message(streamed.TERRAIN_REPORT, fw)
    assert msg is not None                  # (a TERRAIN_REPORT always has values: only FENCE_STATUS may not)
    msg.lat, msg.lon = lat_e7, lon_e7
    return msg


def handle_TERRAIN_CHECK(ctx: Context, msg: Message) -> list[Message]:
    if not (-900_000_000 <= msg.lat <= 900_000_000 and -1_800_000_000 <= msg.lon <= 1_800_000_000):
        return []                                    # AP_Terrain answers only a valid location
    return [terrain_report(ctx.fw, msg.lat, msg.lon)]


HANDLERS = {"TERRAIN_CHECK": handle_TERRAIN_CHECK}
