"""The arguments of a command (COMMAND_LONG, COMMAND_INT, or a mission item flown at once) in one shape,
and the check that makes a global position of one a local target: the commands and the mission
microservice (a guided go-to) both read them."""

from __future__ import annotations

import math
from dataclasses import dataclass

from autopilot.geo import global_to_ned, latlng_valid
from autopilot.mavlink.codec import mavlink
from autopilot.mavlink.context import Context
from autopilot.mavlink.setpoints import MAX_ALTITUDE

MAX_HOME_DISTANCE = 50_000.0     # [m] from the EKF origin, as ArduPilot


@dataclass(frozen=True)
class Command:
    """COMMAND_LONG and COMMAND_INT in one shape; for COMMAND_INT, x and y are lat/lon * 1e7 (or local)."""

    command: int
    p1: float
    p2: float
    p3: float
    p4: float
    x: float          # param5 (COMMAND_LONG) or x (COMMAND_INT)
    y: float
    z: float
    frame: int | None  # None for COMMAND_LONG
    confirmation: int
    sender: tuple[int, int]

    @property
    def is_int(self) -> bool:
        return self.frame is not None



def location_ned(ctx: Context, cmd: Command) -> tuple[float, float, float] | str:
    """Target of a global command as local NED, or why it cannot be one."""
    fw = ctx.fw
    if cmd.is_int:
        lat, lon = cmd.x * 1e-7, cmd.y * 1e-7
        frame = cmd.frame
    else:
        lat, lon = cmd.x, cmd.y
        frame = mavlink.MAV_FRAME_GLOBAL_RELATIVE_ALT
    if not all(math.isfinite(v) for v in (lat, lon, cmd.z)):
        return "non-finite position"
    if not latlng_valid(lat, lon):
        return f"latitude/longitude {lat:g}, {lon:g} out of range"
    if frame in (mavlink.MAV_FRAME_GLOBAL, mavlink.MAV_FRAME_GLOBAL_INT):
        alt_amsl = cmd.z
    elif frame in (mavlink.MAV_FRAME_GLOBAL_RELATIVE_ALT, mavlink.MAV_FRAME_GLOBAL_RELATIVE_ALT_INT,
                   mavlink.MAV_FRAME_GLOBAL_TERRAIN_ALT, mavlink.MAV_FRAME_GLOBAL_TERRAIN_ALT_INT):
        alt_amsl = fw.home.alt_amsl + cmd.z          # flat terrain at home's altitude
    else:
        return f"frame {frame} not supported"
    if abs(alt_amsl - fw.home.alt_amsl) > MAX_ALTITUDE:
        return f"altitude {alt_amsl - fw.home.alt_amsl:g} m from home's is out of range"
    n, e, d = global_to_ned(fw.origin, lat, lon, alt_amsl)
    if math.hypot(n, e) > MAX_HOME_DISTANCE:
        return f"target {math.hypot(n, e) / 1000:.0f} km away"
    return n, e, d
