"""GUIDED (4, ArduCopter's mode_guided.cpp): takeoff, position, velocity, acceleration and attitude targets from
the ground station.
"""

from __future__ import annotations

import math
from enum import Enum

from autopilot import core
from autopilot.attitude import wrap_pi
from autopilot.control import XY, Z
from autopilot.hal import Vec3
from autopilot.modes.base import (
    IDLE,
    LANDED_TAKEOFF,
    RUN_NOW,
    AutoYaw,
    Mode,
    ModeVehicle,
    ModeWake,
    Stopper,
    YawControl,
    fly_in_core,
    path_at_end,
    path_in_core,
    speed_towards,
)
from autopilot.modes.numbers import ModeNumber
from autopilot.navigation import AttitudeTarget, NavSpeeds, StraightLinePath, TargetTrack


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
        self.track: TargetTrack | None = None     # POSVEL's moving position, VEL's velocity
        self.yaw_mode = AutoYaw.HOLD         # hold | fixed | rate | face | roi
        self.yaw_target = 0.0
        self.yaw_rate = 0.0
        self.last_update_us = 0
        self.takeoff_alt = 0.0
        self.stopper: Stopper | None = None
        self.attitude_target = AttitudeTarget((0.0, 0.0, 0.0), None, 0.0)     # ANGLE's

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
            self.track = None
            self.path = self.shaped_path(fw, start, self.target_pos)
        else:
            self.sub = GuidedSub.POSVEL
            self.track = TargetTrack(True, self.target_pos, vel_ned)
            self.path = None
        return None

    @staticmethod
    def shaped_path(fw: ModeVehicle, start: Vec3, target: Vec3) -> StraightLinePath:
        """The path a position target is flown along from ``start``: a straight line at the WPNAV_* limits (as
        DO_CHANGE_SPEED left them), its horizontal part jerk-limited by PSC_JERK_XY, from the vehicle's speed
        towards it."""
        speeds: NavSpeeds = fw.nav_speeds()
        return StraightLinePath(start, target, *speeds, initial_speed=speed_towards(fw, start, target),
                                jerk_xy=abs(fw.params["PSC_JERK_XY"]))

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
        vel = vel_ned if vel_ned is not None else (fw.est.vx, fw.est.vy, fw.est.vz)
        self.track = TargetTrack(False, (fw.est.x, fw.est.y, fw.est.z), vel,
                                 accel_ned if accel_ned is not None else (0.0, 0.0, 0.0))
        self.sub = GuidedSub.VEL
        self.path = None
        self._set_yaw(fw, yaw, yaw_rate, None, None)
        self.last_update_us = fw.time_us

    def set_attitude(self, fw: ModeVehicle, roll: float, pitch: float, yaw: float, climb_rate: float,
                     body_rates: tuple[float, float, float] | None = None) -> None:
        self.attitude_target = AttitudeTarget((roll, pitch, yaw), body_rates, climb_rate)
        self.sub = GuidedSub.ANGLE
        self.path = None
        self.last_update_us = fw.time_us

    # --- the 100 Hz loop ------------------------------------------------------------
    def wake(self, fw: ModeVehicle) -> ModeWake:
        """On the ground (but for an angle target that climbs), a raw target: run() writes nothing; a hold
        whose targets are written already, at the end of a position target's path: it writes what is there
        but the heading (its yaw program); flying a position target's or a takeoff's path: it only advances
        the path until its end (and the heading); a moving position, a velocity, an attitude target: it only
        moves them until they go stale."""
        if fw.land_complete:
            return RUN_NOW if self._climbing_off(fw) else IDLE
        sub = self.sub
        if sub is GuidedSub.RAW:
            return IDLE
        t = fw.targets
        if (sub is GuidedSub.HOLD and t.holds(self.target_pos, t.yaw)) or (
                sub is GuidedSub.POS and path_at_end(fw, self.path)):
            return ModeWake(yaw=self.yaw_program(fw))
        if sub in (GuidedSub.POS, GuidedSub.TAKEOFF):
            return fly_in_core(path_in_core(fw, self.path), self.yaw_program(fw))
        # a moving target, a velocity or an attitude target: run() moves it and writes the targets (the flight
        # core does the same), until the targets stop coming (GUID_TIMEOUT: it brakes then) -- once the kinds of
        # target are its (the core writes the values, not the kinds)
        stale_at = self.last_update_us + int(fw.params["GUID_TIMEOUT"] * 1e6) + 1
        track = self.track
        if sub is GuidedSub.POSVEL and track is not None and t.xy is XY.POS and t.z is Z.POS:
            return ModeWake(stale_at, track, self.yaw_program(fw))
        if sub is GuidedSub.VEL and track is not None and t.xy is XY.VEL and t.z is Z.VEL:
            return ModeWake(stale_at, track, self.yaw_program(fw))
        if sub is GuidedSub.ANGLE and t.xy is XY.ANGLE and t.z is Z.VEL:
            self.attitude_target.q[core.AT_LEAN] = self._lean(fw)      # (what run() would limit the lean to)
            return ModeWake(stale_at, self.attitude_target)
        return RUN_NOW

    @property
    def attitude(self) -> tuple[float, float, float]:
        """The attitude target's roll, pitch, yaw [rad] (moved by its body rates, if given)."""
        return self.attitude_target.angles

    def _climbing_off(self, fw: ModeVehicle) -> bool:
        """Armed on the ground with an attitude target that climbs: run() takes off."""
        return fw.armed and self.sub is GuidedSub.ANGLE and self.attitude_target.climb_rate > 0.0

    @staticmethod
    def _lean(fw: ModeVehicle) -> float:
        return math.radians(fw.params.scaled("ANGLE_MAX"))

    def run(self, fw: ModeVehicle, dt: float) -> None:
        t = fw.targets
        if fw.land_complete:
            if not self._climbing_off(fw):
                return
            fw.land_complete = False           # as ArduCopter's angle control: a climb rate takes off
        timeout_us = int(fw.params["GUID_TIMEOUT"] * 1e6)
        stale = fw.time_us - self.last_update_us > timeout_us
        if self.sub is GuidedSub.ANGLE and stale and self.no_gps:
            # nothing to brake against without a position: level out and stop climbing, as GUIDED_NOGPS
            self.set_attitude(fw, 0.0, 0.0, self.attitude_target.angles[2], 0.0)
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
                self.sub = GuidedSub.HOLD          # (ArduCopter says nothing: the altitude tells it)
        elif self.sub is GuidedSub.POSVEL:
            track = self.track
            assert track is not None, "POSVEL without its track"
            track.advance(dt)                     # the position moves at the velocity
            t.xy, t.z = XY.POS, Z.POS
            t.pos_ned, t.vel_ned, t.accel_ne = track.pos, track.vel, (0.0, 0.0)
        elif self.sub is GuidedSub.VEL:
            # an acceleration target moves the velocity target (kinematically, as ArduCopter's set_accel)
            track = self.track
            assert track is not None, "VEL without its track"
            track.advance(dt)
            t.xy, t.z = XY.VEL, Z.VEL
            t.vel_ned = track.vel
            a = track.accel
            t.accel_ne = (a[0], a[1])
        elif self.sub is GuidedSub.ANGLE:
            att = self.attitude_target
            att.advance(dt, self._lean(fw))       # the body rates move the angles; the lean limited
            t.xy, t.z = XY.ANGLE, Z.VEL
            t.roll, t.pitch = att.lean_targets
            t.vel_ned = (0.0, 0.0, -att.climb_rate)
            t.yaw, t.yaw_rate = att.angles[2], att.yaw_rate        # (the yaw rate fed forward)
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
