"""FOLLOW (23): fly after another MAVLink vehicle (ArduCopter's mode_follow.cpp over AP_Follow, 4.5).

It follows :class:`autopilot.follow.FollowTarget` (AP_Follow), which the link layer feeds.

:class:`Follow` is GUIDED's velocity control fed with the lead's velocity plus FOLL_POS_P times the
distance to the offset point, limited to WPNAV_SPEED / _UP / _DN and slowed near the point (AC_Avoid's
limit_velocity with half the WPNAV accelerations); heading per FOLL_YAW_BEHAVE.  With no target it
holds still.  Entry needs FOLL_ENABLE 1 ("Set FOLL_ENABLE = 1") and a position.
"""

from __future__ import annotations

import math

from autopilot.follow import YAW_DIR_OF_FLIGHT, YAW_FACE_LEAD, YAW_SAME_AS_LEAD, max_speed
from autopilot.modes.base import ModeVehicle
from autopilot.modes.guided import Guided
from autopilot.modes.numbers import ModeNumber


class Follow(Guided):
    """FOLLOW (23), GUIDED's velocity controller fed by :class:`autopilot.follow.FollowTarget`."""

    number = ModeNumber.FOLLOW
    accepts_position_targets = False   # its own targets, not the ground station's

    def enter(self, fw: ModeVehicle) -> str | None:
        if not fw.params["FOLL_ENABLE"]:
            return "Set FOLL_ENABLE = 1"
        return super().enter(fw)

    def exit(self, fw: ModeVehicle) -> None:
        fw.follow.clear_offsets_if_required(fw)

    def wp_ned(self, fw: ModeVehicle) -> tuple[float, float, float] | None:
        """ModeFollow::get_wp: the offset point, from where the vehicle is."""
        b = math.radians(fw.follow.bearing_deg)
        d = fw.follow.dist_xy
        return (fw.est.x + d * math.cos(b), fw.est.y + d * math.sin(b), fw.est.z)

    def run(self, fw: ModeVehicle, dt: float) -> None:
        p = fw.params
        vel = (0.0, 0.0, 0.0)
        yaw = None
        found = fw.follow.distance_and_velocity(fw) if fw.armed and not fw.land_complete else None
        if found is not None:
            dist, offs, lead_vel = found
            kp = p["FOLL_POS_P"]
            vn, ve, vd = (lv + o * kp for lv, o in zip(lead_vel, offs))
            speed_xy, up, down, accel_xy, accel_z = fw.nav_speeds()
            speed = math.hypot(vn, ve)
            if speed > speed_xy > 0.0:
                vn, ve = vn * speed_xy / speed, ve * speed_xy / speed
            vd = max(-up, min(down, vd))
            speed = math.hypot(vn, ve)
            if speed > 0.0:          # slow down nearing the point (along the desired velocity, as ArduCopter)
                un, ue = vn / speed, ve / speed
                allowed = max_speed(p["PSC_POSXY_P"], accel_xy * 0.5, math.hypot(offs[0], offs[1]), dt)
                if speed > allowed:
                    vn, ve = vn + un * (allowed - speed), ve + ue * (allowed - speed)
            vz_max = max_speed(p["PSC_POSZ_P"], accel_z * 0.5, abs(offs[2]), dt)
            vd = max(-vz_max, min(vz_max, vd))
            vel = (vn, ve, vd)
            behave = int(p["FOLL_YAW_BEHAVE"])
            if behave == YAW_FACE_LEAD and math.hypot(dist[0], dist[1]) > 1.0:
                yaw = math.atan2(dist[1], dist[0])
            elif behave == YAW_SAME_AS_LEAD and (lead_heading := fw.follow.heading(fw)) is not None:
                yaw = math.radians(lead_heading)
            elif behave == YAW_DIR_OF_FLIGHT and math.hypot(vn, ve) > 1.0:
                yaw = math.atan2(ve, vn)
        self.set_velocity(fw, vel, yaw=yaw)
        super().run(fw, dt)
