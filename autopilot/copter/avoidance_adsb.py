"""avoidance_adsb.cpp: ArduCopter's AP_Avoidance_Copter -- what the vehicle does about an ADS-B threat -- and
the 10 Hz task that runs AP_ADSB then AP_Avoidance (Copter::avoidance_adsb_update).

At a fail threat (:mod:`autopilot.avoidance`) AVD_F_ACTION: 2 climb (if above the obstacle) or descend (not
below RTL_ALT) at the waypoint speeds, 3 move horizontally away at WPNAV_SPEED, 4 move away perpendicular to
its velocity in 3D -- each in the AVOID_ADSB mode, entered once at the start (its velocity refreshed every
update) -- 5 RTL, 6 LOITER (entered once); nothing in LAND, THROW or FLIP; landed, disarm instead.  Once the
threat clears, AVD_F_RCVRY -- only if the mode is still the one avoidance chose: 0 stay, 1 back to the
mode before, 2 RTL, 3 AUTO again if it was AUTO; a mode that cannot be entered gives RTL, then LAND.  The
ground stations hear of it as COLLISION.
"""

from __future__ import annotations

from typing import Protocol

from autopilot.adsb import Adsb
from autopilot.avoidance import (
    ACTION_ASCEND_OR_DESCEND,
    ACTION_HOVER,
    ACTION_MOVE_HORIZONTALLY,
    ACTION_MOVE_PERPENDICULAR,
    ACTION_NONE,
    ACTION_REPORT,
    ACTION_RTL,
    RECOVERY_RTL,
    REMAIN_IN_AVOID_ADSB,
    RESUME_IF_AUTO_ELSE_LOITER,
    RESUME_PREVIOUS_FLIGHTMODE,
    Avoidance,
    Obstacle,
)
from autopilot.copter.vehicle import Copter
from autopilot.geo import Location
from autopilot.hal import TrafficReceiver
from autopilot.mavlink.codec import mavlink
from autopilot.modes.guided import Guided
from autopilot.modes.numbers import ModeNumber, ModeReason

M = ModeNumber


class AvoidingVehicle(Copter, Protocol):
    """The vehicle as ADS-B avoidance sees it: the Copter's files, where it is, why its mode is what it is."""

    mode_reason: int

    @property
    def adsb(self) -> Adsb: ...
    @property
    def traffic_receiver(self) -> TrafficReceiver | None: ...

    def location(self) -> Location: ...
    def guided_mode_velocity(self, mode: Guided, vel_ned: tuple[float, float, float]) -> None: ...


class CopterAvoidance(Avoidance):
    def __init__(self, fw: AvoidingVehicle) -> None:
        super().__init__()
        self.fw = fw
        self.failsafe = False            # Copter's failsafe.adsb
        self.prev_mode = int(M.STABILIZE)

    # --- the 10 Hz task ------------------------------------------------------------------------------------
    def idle(self) -> bool:
        """Nothing for the task to do: no receiver type, avoidance off and not to be switched off."""
        p = self.fw.params
        return not p["ADSB_TYPE"] and not p["AVD_ENABLE"] and self.obstacles is None and not self.fw.adsb.enabled

    def update(self) -> None:  # type: ignore[override]
        fw = self.fw
        p = fw.params
        here = fw.location() if fw.position_ok else None
        fw.adsb.update(p, here, fw.time_us, fw.traffic_receiver)
        e = fw.est
        super().update(p, fw.adsb, here, (e.vx, e.vy, e.vz) if here is not None else None, fw.time_us // 1000)

    # --- AP_Avoidance_Copter -------------------------------------------------------------------------------
    def handle_avoidance(self, obstacle: Obstacle, action: int) -> int:
        fw = self.fw
        change = False
        if not self.failsafe:
            self.failsafe, change = True, True
            self.prev_mode = int(fw.mode.number)
        if fw.mode.number in (M.LAND, M.THROW, M.FLIP):
            action = ACTION_NONE
        if action > ACTION_REPORT and self._should_disarm():
            fw.disarm("ADS-B collision action")
            return ACTION_NONE
        if action == ACTION_RTL:
            if change and not fw.set_mode(M.RTL, ModeReason.AVOIDANCE)[0]:
                action = ACTION_NONE
        elif action == ACTION_HOVER:
            if change and not fw.set_mode(M.LOITER, ModeReason.AVOIDANCE)[0]:
                action = ACTION_NONE
        elif action in (ACTION_ASCEND_OR_DESCEND, ACTION_MOVE_HORIZONTALLY, ACTION_MOVE_PERPENDICULAR):
            if not self._avoid(obstacle, action, change):
                action = ACTION_NONE
        return action

    def handle_recovery(self, recovery: int) -> None:
        fw = self.fw
        if not self.failsafe:
            return
        self.failsafe = False
        if fw.mode_reason != ModeReason.AVOIDANCE:
            return                      # (someone changed the mode since: theirs stands)
        if recovery == REMAIN_IN_AVOID_ADSB:
            return
        if recovery == RESUME_PREVIOUS_FLIGHTMODE:
            self._set_mode_else_rtl_else_land(self.prev_mode)
        elif recovery == RECOVERY_RTL:
            self._set_mode_else_rtl_else_land(M.RTL)
        elif recovery == RESUME_IF_AUTO_ELSE_LOITER and self.prev_mode == M.AUTO:
            self._set_mode_else_rtl_else_land(M.AUTO)

    def notify(self, obstacle: Obstacle, action: int) -> None:
        self.fw.gcs.broadcast(mavlink.MAVLink_collision_message(
            obstacle.src, obstacle.src_id & 0xFFFFFFFF, action, obstacle.threat_level,
            obstacle.time_to_closest_approach_s, obstacle.closest_approach_d_m, obstacle.closest_approach_ne_m))

    # --- helpers ---------------------------------------------------------------------------------------------
    def _should_disarm(self) -> bool:
        """Copter::should_disarm_on_failsafe: landed; in STABILIZE or ACRO, the throttle at zero too."""
        fw = self.fw
        if fw.mode.number in (M.STABILIZE, M.ACRO):
            return not fw.rc.throttle_raised(fw.params) or fw.land_complete
        return fw.land_complete

    def _set_mode_else_rtl_else_land(self, number: int) -> None:
        fw = self.fw
        for mode in (number, M.RTL):
            if fw.set_mode(mode, ModeReason.AVOIDANCE_RECOVERY)[0]:
                return
        fw.set_mode(M.LAND, ModeReason.AVOIDANCE_RECOVERY)

    def _avoid(self, obstacle: Obstacle, action: int, allow_mode_change: bool) -> bool:
        """AVOID_ADSB's velocity away from ``obstacle`` (handle_avoidance_vertical / _horizontal /
        _perpendicular); False if the mode is not AVOID_ADSB or there is no way away."""
        fw = self.fw
        if allow_mode_change and fw.mode.number != M.AVOID_ADSB:
            if not fw.set_mode(M.AVOID_ADSB, ModeReason.AVOIDANCE)[0]:
                return False
        mode = fw.mode
        if mode.number != M.AVOID_ADSB or not isinstance(mode, Guided):
            return False
        p = fw.params
        speed_xy, speed_up, speed_dn = p.scaled("WPNAV_SPEED"), p.scaled("WPNAV_SPEED_UP"), p.scaled("WPNAV_SPEED_DN")
        here = fw.location()
        # (ArduCopter's get_altitude_minimum is RTL_ALT, compared with its altitude above the origin)
        low = fw.origin.alt_amsl + p.scaled("RTL_ALT") > here.alt_amsl
        if action == ACTION_ASCEND_OR_DESCEND:
            up = speed_up if here.alt_amsl > obstacle.alt_m else (0.0 if low else -speed_dn)
            north, east = 0.0, 0.0
        else:
            away = self.vector_away(obstacle, here)
            if away is None:
                return False
            north, east, up = away
            if action == ACTION_MOVE_HORIZONTALLY:
                length = (north * north + east * east) ** 0.5
                if length < 1e-6:
                    return False
                north, east, up = north / length * speed_xy, east / length * speed_xy, 0.0
            else:
                north, east = north * speed_xy, east * speed_xy
                up = up * speed_up if up > 0.0 else (0.0 if low else up * speed_dn)
        fw.guided_mode_velocity(mode, (north, east, -up))
        return True
