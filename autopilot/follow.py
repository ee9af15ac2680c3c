"""AP_Follow: what is known of the lead vehicle FOLLOW flies after.

:class:`FollowTarget` keeps the lead's last position, velocity and heading from the GLOBAL_POSITION_INT or
FOLLOW_TARGET it sends (from FOLL_SYSID, or the first vehicle heard when 0), projects the position forward
by the velocity, and gives the distance to it with the FOLL_OFS_* offset added (all three 0: the offset
when following starts, "N-E-D follow offset loaded", cleared when FOLLOW is left).  A lead unheard for 3 s,
or farther than FOLL_DIST_MAX, is no target.  (A library, as ArduPilot's: the link layer feeds it, the
FOLLOW mode reads it.)
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import Protocol

from autopilot.geo import Location, global_to_ned, ned_to_global
from autopilot.hal import Vec3
from autopilot.logger import LoggedVehicle, Logger
from autopilot.navigation import sqrt_controller
from autopilot.rotation import quat_to_euler
from autopilot.severity import SEV_INFO


class FollowVehicle(LoggedVehicle, Protocol):
    """What AP_Follow reads of the vehicle (the logger's view, and who we are, where the origin is, the log):
    the link layer's and the FOLLOW mode's views both give it."""

    @property
    def sysid(self) -> int: ...
    @property
    def origin(self) -> Location: ...
    @property
    def logger(self) -> Logger: ...


TIMEOUT_US = 3_000_000             # AP_FOLLOW_TIMEOUT_MS


SYSID_TIMEOUT_US = 10_000_000      # AP_FOLLOW_SYSID_TIMEOUT_MS: an automatic FOLL_SYSID is forgotten
YAW_NONE, YAW_FACE_LEAD, YAW_SAME_AS_LEAD, YAW_DIR_OF_FLIGHT = 0, 1, 2, 3
OFS_NED, OFS_RELATIVE = 0, 1


OFFSETS = ("FOLL_OFS_X", "FOLL_OFS_Y", "FOLL_OFS_Z")


def _rotate_xy(v: Vec3, angle_deg: float) -> Vec3:
    """``v`` turned clockwise (seen from above) by ``angle_deg``: AP_Follow::rotate_vector."""
    c, s = math.cos(math.radians(angle_deg)), math.sin(math.radians(angle_deg))
    return (v[0] * c - v[1] * s, v[0] * s + v[1] * c, v[2])


def max_speed(kp: float, accel: float, distance: float, dt: float) -> float:
    """AC_Avoid::get_max_speed: the speed from which ``accel`` stops in ``distance`` (sqrt_controller)."""
    if kp <= 0.0:
        return math.sqrt(max(0.0, 2.0 * distance * accel))
    speed = sqrt_controller(distance, kp, accel)
    return min(speed, distance / dt) if dt > 0.0 else speed


class FollowTarget:
    """AP_Follow: what is known of the lead vehicle."""

    def __init__(self) -> None:
        self.pos_ned: tuple[float, float, float] | None = None     # local NED from our origin [m]
        self.vel_ned = (0.0, 0.0, 0.0)
        self.heading_deg = 0.0
        self.location_us = 0                  # when the position came (0: never)
        self.heading_us = 0
        self.automatic_sysid = False
        self.offsets_were_zero = False
        self.dist_xy = 0.0                    # to the offset point, for NAV_CONTROLLER_OUTPUT
        self.bearing_deg = 0.0

    def _should_handle(self, fw: FollowVehicle, sysid: int) -> bool:
        p = fw.params
        if self.automatic_sysid and (not self.location_us or fw.time_us - self.location_us > SYSID_TIMEOUT_US):
            p.set("FOLL_SYSID", 0)
            self.automatic_sysid = False
        if not p["FOLL_ENABLE"] or sysid == fw.sysid:
            return False
        return not p["FOLL_SYSID"] or sysid == p["FOLL_SYSID"]

    def _heard(self, fw: FollowVehicle, sysid: int) -> None:
        self._log(fw)
        if not fw.params["FOLL_SYSID"]:
            fw.params.set("FOLL_SYSID", sysid)     # in memory, as AP_Follow's _sysid.set
            self.automatic_sysid = True

    def global_position(self, fw: FollowVehicle, sysid: int, lat_e7: int, lon_e7: int, alt_mm: int, relative_alt_mm: int,
                        vel_cms: tuple[int, int, int], hdg_cdeg: int) -> None:
        """GLOBAL_POSITION_INT from another vehicle (AP_Follow::handle_global_position_int_message)."""
        if not self._should_handle(fw, sysid) or (lat_e7 == 0 and lon_e7 == 0):
            return
        n, e, d = global_to_ned(fw.origin, lat_e7 * 1e-7, lon_e7 * 1e-7, alt_mm * 1e-3)
        if fw.params["FOLL_ALT_TYPE"] == 1:
            d = fw.home_ned[2] - relative_alt_mm * 1e-3
        self.pos_ned = (n, e, d)
        self.vel_ned = (vel_cms[0] * 0.01, vel_cms[1] * 0.01, vel_cms[2] * 0.01)
        self.location_us = fw.time_us
        if hdg_cdeg <= 36000:
            self.heading_deg, self.heading_us = hdg_cdeg * 0.01, fw.time_us
        self._heard(fw, sysid)

    def follow_target(self, fw: FollowVehicle, sysid: int, lat_e7: int, lon_e7: int, alt_m: float, capabilities: int,
                      vel_ned: Sequence[float], q: Sequence[float]) -> None:
        """FOLLOW_TARGET (AP_Follow::handle_follow_target_message): position needed, velocity and attitude
        if its est_capabilities say so; the altitude is AMSL."""
        if not self._should_handle(fw, sysid) or (lat_e7 == 0 and lon_e7 == 0) or not capabilities & 1:
            return
        self.pos_ned = global_to_ned(fw.origin, lat_e7 * 1e-7, lon_e7 * 1e-7, alt_m)
        self.vel_ned = (float(vel_ned[0]), float(vel_ned[1]), float(vel_ned[2])) if capabilities & 2 else (0.0, 0.0, 0.0)
        self.location_us = fw.time_us
        if capabilities & 8:
            w, x, y, z = q
            self.heading_deg = math.degrees(quat_to_euler(w, x, y, z)[2])
            self.heading_us = fw.time_us
        self._heard(fw, sysid)

    def _log(self, fw: FollowVehicle) -> None:
        """FOLL (AP_Follow::Log_Write_FOLL): the lead's reported position and velocity [cm AMSL]; the estimate
        columns hold the same (the estimate is the report projected by no time at all)."""
        if not fw.logger.open or self.pos_ned is None:
            return
        loc = ned_to_global(fw.origin, *self.pos_ned)
        lat, lon, alt_cm = int(round(loc.lat_deg * 1e7)), int(round(loc.lon_deg * 1e7)), int(round(loc.alt_amsl * 100))
        fw.logger.record("FOLL", fw.time_us, lat, lon, alt_cm, *self.vel_ned, lat, lon, alt_cm)

    def heading(self, fw: FollowVehicle) -> float | None:
        if not fw.params["FOLL_ENABLE"] or not self.heading_us or fw.time_us - self.heading_us > TIMEOUT_US:
            return None
        return self.heading_deg

    def _estimate(self, fw: FollowVehicle) -> tuple[Vec3, Vec3] | None:
        if not fw.params["FOLL_ENABLE"] or not self.location_us or fw.time_us - self.location_us > TIMEOUT_US:
            return None
        dt = (fw.time_us - self.location_us) * 1e-6
        if self.pos_ned is None:
            return None
        p, v = self.pos_ned, self.vel_ned
        return (p[0] + v[0] * dt, p[1] + v[1] * dt, p[2] + v[2] * dt), v

    def _offsets(self, fw: FollowVehicle, dist_ned: Vec3) -> Vec3 | None:
        p = fw.params
        off: Vec3 = (p[OFFSETS[0]], p[OFFSETS[1]], p[OFFSETS[2]])
        if off == (0.0, 0.0, 0.0):                       # init_offsets_if_required
            self.offsets_were_zero = True
            hdg = self.heading(fw)
            if p["FOLL_OFS_TYPE"] == OFS_RELATIVE and hdg is not None:
                off = _rotate_xy((-dist_ned[0], -dist_ned[1], -dist_ned[2]), -hdg)
                fw.statustext(SEV_INFO, "Relative follow offset loaded")
            else:
                off = (-dist_ned[0], -dist_ned[1], -dist_ned[2])
                p.set("FOLL_OFS_TYPE", OFS_NED)
                fw.statustext(SEV_INFO, "N-E-D follow offset loaded")
            for name, value in zip(OFFSETS, off):
                p.set(name, p.spec(name).coerce(max(-100.0, min(100.0, value))))
            off = (p[OFFSETS[0]], p[OFFSETS[1]], p[OFFSETS[2]])
        if off == (0.0, 0.0, 0.0) or p["FOLL_OFS_TYPE"] == OFS_NED:
            return off
        hdg = self.heading(fw)
        return None if hdg is None else _rotate_xy(off, hdg)

    def clear_offsets_if_required(self, fw: FollowVehicle) -> None:
        if self.offsets_were_zero:
            for name in OFFSETS:
                fw.params.set(name, 0.0)
            self.offsets_were_zero = False

    def distance_and_velocity(self, fw: FollowVehicle) -> tuple[Vec3, Vec3, Vec3] | None:
        """(distance to the lead, distance to the offset point, the lead's velocity), NED [m], [m/s];
        None without a target (AP_Follow::get_target_dist_and_vel_ned)."""
        est = self._estimate(fw)
        self.dist_xy = self.bearing_deg = 0.0
        if est is None:
            return None
        pos, vel = est
        e = fw.est
        dist = (pos[0] - e.x, pos[1] - e.y, pos[2] - e.z)
        limit = fw.params["FOLL_DIST_MAX"]
        if limit > 0.0 and math.sqrt(sum(d * d for d in dist)) > limit:
            return None
        off = self._offsets(fw, dist)
        if off is None:
            return None
        with_offs = (dist[0] + off[0], dist[1] + off[1], dist[2] + off[2])
        if with_offs[0] or with_offs[1]:
            self.dist_xy = math.hypot(with_offs[0], with_offs[1])
            self.bearing_deg = math.degrees(math.atan2(with_offs[1], with_offs[0]))
        return dist, with_offs, vel
