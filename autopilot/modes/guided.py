"""GUIDED (4, ArduCopter's mode_guided.cpp): takeoff, position, velocity, acceleration and attitude targets from
the ground station.
"""

from __future__ import annotations

import math
from enum import Enum

from autopilot.attitude import wrap_pi
from autopilot.control import XY, Z
from autopilot.hal import Vec3
from autopilot.modes.base import (
    LANDED_TAKEOFF,
    AutoYaw,
    Mode,
    ModeVehicle,
    Stopper,
    YawControl,
    path_at_end,
    path_in_core,
    speed_towards,
)
from autopilot.modes.numbers import ModeNumber
from autopilot.navigation import Descent, NavSpeeds, StraightLinePath
from autopilot.severity import SEV_INFO


class GuidedSub(Enum):
    """What GUIDED is flying (ArduCopter's ModeGuided::SubMode, and the states between its targets)."""
    IDLE = "idle"            # entered, no target yet
    HOLD = "hold"            # holding where it stopped (or where the takeoff ended)
    TAKEOFF = "takeoff"      # NAV_TAKEOFF's climb (SubMode::TakeOff)
    POS = "pos"              # a position target flown as a path (SubMode::WP / Pos)
    POSVEL = "posvel"        # position with velocity feed-forward (SubMode::PosVelAccel)
    RAW = "raw"              # a position target held as given, no path
    VEL = "vel"              # a velocity (and acceleration) target (SubMode::VelAccel / Accel)
    ANGLE = "angle"          # an attitude target with a climb rate (SubMode::Angle)
    STOPPING = "stopping"    # the velocity or attitude targets stopped coming: braking to a hold


class Guided(YawControl, Mode):
    """GUIDED (4): targets from the ground station (position, velocity, acceleration, attitude)."""

    number = ModeNumber.GUIDED
    allows_arming, is_autopilot = True, True
    accepts_position_targets = accepts_attitude_targets = True
    no_gps = False

    def __init__(self) -> None:
        self.sub = GuidedSub.IDLE
        self.path: StraightLinePath | None = None
        self.target_pos = (0.0, 0.0, 0.0)
        self.target_vel = (0.0, 0.0, 0.0)
        self.target_accel = (0.0, 0.0, 0.0)
        self.yaw_mode = AutoYaw.HOLD         # hold | fixed | rate | face | roi
        self.yaw_target = 0.0
        self.yaw_rate = 0.0
        self.last_update_us = 0
        self.takeoff_alt = 0.0
        self.stopper: Stopper | None = None
        self.attitude = (0.0, 0.0, 0.0)
        self.attitude_rates: tuple[float, float, float] | None = None
        self.climb_rate = 0.0

    def enter(self, fw: ModeVehicle) -> str | None:
        fw.reset_nav_speeds()
        self.yaw_mode, self.yaw_target, self.yaw_rate = AutoYaw.HOLD, fw.est.yaw, 0.0
        self._hold_here(fw)
        return None

    def _hold_here(self, fw: ModeVehicle) -> None:
        self.sub = GuidedSub.HOLD
        self.path = None
        self.target_pos = (fw.est.x, fw.est.y, fw.est.z)
        fw.targets.hold(self.target_pos, fw.est.yaw)

    def pause(self, fw: ModeVehicle) -> bool:
        """ModeGuided::pause: a path slows to a stop on its line; any other target is held where it is."""
        if self.path is not None:
            self.path.paused = True
        elif self.sub not in (GuidedSub.HOLD, GuidedSub.RAW):
            self._hold_here(fw)
        return True

    def resume(self, fw: ModeVehicle) -> bool:
        if self.path is None or not self.path.paused:
            return False
        self.path.paused = False
        return True

    # --- requests from the ground station (validated by the caller) -----------------
    def start_takeoff(self, fw: ModeVehicle, alt_above_home: float) -> str | None:
        if not fw.armed:
            return "Takeoff: vehicle is not armed"
        if not fw.land_complete:
            return "Takeoff: already flying"
        if alt_above_home <= 0.0:
            return "Takeoff: altitude must be above home"
        fw.land_complete = False
        start = (fw.est.x, fw.est.y, fw.est.z)
        end = (start[0], start[1], fw.home_ned[2] - alt_above_home)
        self.takeoff_alt = alt_above_home
        self.sub = GuidedSub.TAKEOFF
        self.yaw_mode, self.yaw_target = AutoYaw.FIXED, fw.est.yaw
        self.target_pos = end
        self.path = StraightLinePath(start, end, *fw.nav_speeds())
        fw.statustext(SEV_INFO, f"Takeoff to {alt_above_home:.1f} m")
        return None

    def set_position(self, fw: ModeVehicle, pos_ned: Vec3, yaw: float | None = None, yaw_rate: float | None = None,
                     vel_ned: Vec3 | None = None) -> str | None:
        """Fly to ``pos_ned`` along a shaped path, or (with ``vel_ned``) track a moving position.

        Returns why the target is refused (outside an enabled fence, as ArduCopter's set_destination), else None.
        """
        why = fw.fence_refuses(pos_ned)
        if why:
            return why
        start = (fw.targets.pos_ned if self.sub is GuidedSub.POS and self.path is not None and not self.path.done
                 else (fw.est.x, fw.est.y, fw.est.z))
        self.target_pos = (pos_ned[0], pos_ned[1], pos_ned[2])
        self._set_yaw(fw, yaw, yaw_rate, start, self.target_pos)
        self.last_update_us = fw.time_us
        if vel_ned is None:
            self.sub = GuidedSub.POS
            self.target_vel = (0.0, 0.0, 0.0)
            speeds: NavSpeeds = fw.nav_speeds()
            self.path = StraightLinePath(start, self.target_pos, *speeds,
                                         initial_speed=speed_towards(fw, start, self.target_pos))
        else:
            self.sub = GuidedSub.POSVEL
            self.target_vel = (vel_ned[0], vel_ned[1], vel_ned[2])
            self.path = None
        return None

    def set_raw(self, fw: ModeVehicle, pos_ned: Vec3, yaw: float, vel_ned: Vec3 = (0.0, 0.0, 0.0)) -> None:
        """Hand a position target to the controller as it is, without path shaping (experiments)."""
        self.sub = GuidedSub.RAW
        self.path = None
        self.target_pos = (pos_ned[0], pos_ned[1], pos_ned[2])
        self.yaw_mode, self.yaw_target, self.yaw_rate = AutoYaw.FIXED, wrap_pi(yaw), 0.0
        t = fw.targets
        t.hold(pos_ned, yaw)
        t.vel_ned = (vel_ned[0], vel_ned[1], vel_ned[2])

    def set_velocity(self, fw: ModeVehicle, vel_ned: Vec3 | None, accel_ned: Vec3 | None = None, yaw: float | None = None,
                     yaw_rate: float | None = None) -> None:
        self.target_vel = (vel_ned[0], vel_ned[1], vel_ned[2]) if vel_ned is not None else (fw.est.vx, fw.est.vy, fw.est.vz)
        self.target_accel = (accel_ned[0], accel_ned[1], accel_ned[2]) if accel_ned is not None else (0.0, 0.0, 0.0)
        self.sub = GuidedSub.VEL
        self.path = None
        self._set_yaw(fw, yaw, yaw_rate, None, None)
        self.last_update_us = fw.time_us

    def set_attitude(self, fw: ModeVehicle, roll: float, pitch: float, yaw: float, climb_rate: float,
                     body_rates: tuple[float, float, float] | None = None) -> None:
        self.attitude = (roll, pitch, yaw)
        self.attitude_rates = body_rates
        self.climb_rate = climb_rate
        self.sub = GuidedSub.ANGLE
        self.path = None
        self.last_update_us = fw.time_us

    # --- the 100 Hz loop ------------------------------------------------------------
    def quiet(self, fw: ModeVehicle) -> bool:
        """On the ground (but for an angle target that climbs), a raw target, or a hold whose targets are
        written already with a settled heading: run() would write what is there."""
        if fw.land_complete:
            return not (fw.armed and self.sub is GuidedSub.ANGLE and self.climb_rate > 0.0)
        if self.sub is GuidedSub.RAW:
            return True
        t = fw.targets
        if self.sub is GuidedSub.HOLD:
            if not t.holds(self.target_pos, t.yaw):
                return False
        elif self.sub is not GuidedSub.POS or not path_at_end(fw, self.path):
            return False
        return self._yaw_quiet(fw, False)

    def core_path(self, fw: ModeVehicle) -> StraightLinePath | Descent | None:
        """Flying a position target's or a takeoff's path (run() would only advance it until its end)."""
        if self.sub not in (GuidedSub.POS, GuidedSub.TAKEOFF):
            return None
        return path_in_core(fw, self.path, self._yaw_quiet(fw, True))

    def run(self, fw: ModeVehicle, dt: float) -> None:
        t = fw.targets
        if fw.land_complete:
            if not (fw.armed and self.sub is GuidedSub.ANGLE and self.climb_rate > 0.0):
                return
            fw.land_complete = False           # as ArduCopter's angle control: a climb rate takes off
        timeout_us = int(fw.params["GUID_TIMEOUT"] * 1e6)
        stale = fw.time_us - self.last_update_us > timeout_us
        if self.sub is GuidedSub.ANGLE and stale and self.no_gps:
            # nothing to brake against without a position: level out and stop climbing, as GUIDED_NOGPS
            self.set_attitude(fw, 0.0, 0.0, self.attitude[2], 0.0)
            stale = False
        if self.sub in (GuidedSub.VEL, GuidedSub.POSVEL, GuidedSub.ANGLE) and stale:
            self.sub = GuidedSub.STOPPING
            self.stopper = Stopper(fw, fw.params.scaled("BRAKE_DECEL"))
        if self.sub is GuidedSub.STOPPING:
            stopper = self.stopper
            assert stopper is not None, "stopping without a stopper"
            stopper.run(fw, dt)
            if stopper.stopped:
                self.sub = GuidedSub.HOLD
                self.target_pos = t.pos_ned
            return
        if self.sub in (GuidedSub.TAKEOFF, GuidedSub.POS):
            pos, vel = self.line.advance(dt)
            t.xy, t.z = XY.POS, Z.POS
            t.pos_ned, t.vel_ned, t.accel_ne = pos, vel, self.line.accel[:2]
            if self.sub is GuidedSub.TAKEOFF and self.line.done and abs(fw.est.z - self.target_pos[2]) < 0.1:
                self.sub = GuidedSub.HOLD
                fw.statustext(SEV_INFO, "Takeoff complete")
        elif self.sub is GuidedSub.POSVEL:
            v = self.target_vel
            pos = self.target_pos
            self.target_pos = (pos[0] + v[0] * dt, pos[1] + v[1] * dt, pos[2] + v[2] * dt)
            t.xy, t.z = XY.POS, Z.POS
            t.pos_ned, t.vel_ned, t.accel_ne = self.target_pos, v, (0.0, 0.0)
        elif self.sub is GuidedSub.VEL:
            # an acceleration target moves the velocity target (kinematically, as ArduCopter's set_accel)
            a = self.target_accel
            if a != (0.0, 0.0, 0.0):
                v = self.target_vel
                self.target_vel = (v[0] + a[0] * dt, v[1] + a[1] * dt, v[2] + a[2] * dt)
            t.xy, t.z = XY.VEL, Z.VEL
            t.vel_ned = self.target_vel
            t.accel_ne = a[:2]
        elif self.sub is GuidedSub.ANGLE:
            roll, pitch, yaw = self.attitude
            yaw_rate = 0.0
            if self.attitude_rates is not None:
                p, q, r = self.attitude_rates
                roll, pitch, yaw = roll + p * dt, pitch + q * dt, wrap_pi(yaw + r * dt)
                self.attitude = (roll, pitch, yaw)
                yaw_rate = r                  # fed forward, as ArduCopter's body-rate input
            lean = math.radians(fw.params.scaled("ANGLE_MAX"))
            t.xy, t.z = XY.ANGLE, Z.VEL
            t.roll, t.pitch = max(-lean, min(lean, roll)), max(-lean, min(lean, pitch))
            t.vel_ned = (0.0, 0.0, -self.climb_rate)
            t.yaw, t.yaw_rate = yaw, yaw_rate
            return
        elif self.sub is GuidedSub.RAW:
            return
        else:  # hold
            t.hold(self.target_pos, t.yaw)
        self._run_yaw(fw, dt)

    def landed_state(self, fw: ModeVehicle) -> int:
        if fw.armed and self.sub is GuidedSub.TAKEOFF:
            return LANDED_TAKEOFF
        return super().landed_state(fw)
