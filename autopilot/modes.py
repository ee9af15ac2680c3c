"""Flight modes with ArduCopter's numbers and behaviour.

Each mode's ``run`` is called by the firmware's ``mode`` task (100 Hz) and
writes the cascade's :class:`~autopilot.control.Targets`.  While the vehicle
is landed (``fw.land_complete``) the motors idle and no mode flies it until a
takeoff starts.  A mode refusing entry returns the reason (for STATUSTEXT).
"""

from __future__ import annotations

import math

from autopilot import core
from autopilot.attitude import wrap_pi
from autopilot.navigation import Descent, StraightLinePath, descent_speeds

NEVER_US = 1 << 62           # a time that never comes [us]

# MAV_LANDED_STATE
LANDED_UNDEFINED, LANDED_ON_GROUND, LANDED_IN_AIR, LANDED_TAKEOFF, LANDED_LANDING = 0, 1, 2, 3, 4


class Mode:
    number = -1
    name = "?"
    allows_arming = False
    autonomous = False          # MAV_MODE_FLAG_GUIDED_ENABLED in the heartbeat
    requires_position = True    # ArduCopter's requires_GPS(): refused until the EKF has a position
    allows_flip = False         # ArduCopter's allows_flip(): FLIP can be entered from this mode
    has_manual_throttle = False  # ArduCopter's has_manual_throttle(): the pilot's stick is the throttle
    auto_disarm = True           # armed on the ground, disarm after DISARM_DELAY (THROW: never)
    init_failure_is_final = False  # a refusal of enter() is the whole text (no "init failed" after it)

    def enter(self, fw) -> str | None:
        """Prepare the mode; return None on success, else what the mode says of it ("" for nothing; the firmware
        then says "Mode change to NAME failed: init failed", as Copter::set_mode)."""
        return None

    def arming_allowed(self, fw) -> bool:
        return self.allows_arming

    def exit(self, fw) -> None:
        pass

    def motors_stopped(self, fw) -> bool:
        """True while the mode keeps the armed motors stopped (THROW waiting for its throw)."""
        return False

    def wp_ned(self, fw) -> tuple[float, float, float] | None:
        """Where the mode is going, if it says so itself (ArduCopter's get_wp); None: see the path."""
        return None

    #: run() does nothing while the vehicle is disarmed on the ground (it returns before touching anything)
    idle_when_landed = False

    def quiet(self, fw) -> bool:
        """True when :meth:`run` would change nothing now and in the loop periods that follow while only the
        flight core runs (the firmware may then leave it out of those periods; see Firmware.quiet_ticks).
        By default: disarmed on the ground, in a mode that does nothing there (:attr:`idle_when_landed`) --
        neither changes without a task or a message, which end the quiet periods."""
        return self.idle_when_landed and fw.land_complete and not fw.armed

    def quiet_until_us(self, fw) -> int:
        """While :meth:`quiet`: the time [us] from which :meth:`run` would act again (a hold that ends)."""
        return NEVER_US

    def core_path(self, fw):
        """What the flight core may fly for the mode in the loop periods that follow, when that is all
        :meth:`run` would do: a straight-line path (:class:`autopilot.navigation.StraightLinePath`) whose
        advance gives the targets, until its end (where the run stops: the mode decides what comes next),
        or a landing descent (:class:`autopilot.navigation.Descent`, until touchdown); None if neither."""
        return None

    def run(self, fw, dt: float) -> None:
        raise NotImplementedError

    def pause(self, fw) -> bool:
        """DO_PAUSE_CONTINUE 0 (ArduCopter's Mode::pause): True if the mode stopped to hold."""
        return False

    def resume(self, fw) -> bool:
        """DO_PAUSE_CONTINUE 1: True if a paused movement goes on."""
        return False

    def landed_state(self, fw) -> int:
        if not fw.armed or fw.land_complete:
            return LANDED_ON_GROUND
        return LANDED_IN_AIR


def speed_towards(fw, start, end) -> float:
    """The vehicle's speed along the line from ``start`` to ``end`` (0 if moving away) [m/s]."""
    d = [e - s for s, e in zip(start, end)]
    n = math.sqrt(sum(v * v for v in d))
    if n < 1e-6:
        return 0.0
    return max(0.0, (fw.est.vx * d[0] + fw.est.vy * d[1] + fw.est.vz * d[2]) / n)


def _face(fw, start, end, current_yaw: float) -> float:
    """Heading from ``start`` to ``end`` if the move is long enough to have one, else ``current_yaw``."""
    dn, de = end[0] - start[0], end[1] - start[1]
    if math.hypot(dn, de) < 2.0:
        return current_yaw
    return math.atan2(de, dn)


class _Stopper:
    """Brings the vehicle to rest at a fixed deceleration, then holds where it stopped."""

    def __init__(self, fw, decel: float):
        self.decel = decel
        self.vel = [fw.est.vx, fw.est.vy, fw.est.vz]
        self.stopped = False
        self.yaw = fw.est.yaw

    def run(self, fw, dt: float) -> None:
        t = fw.targets
        if not self.stopped:
            speed = math.sqrt(sum(v * v for v in self.vel))
            new_speed = max(0.0, speed - self.decel * dt)
            scale = new_speed / speed if speed > 1e-6 else 0.0
            self.vel = [v * scale for v in self.vel]
            if new_speed == 0.0:
                self.stopped = True
                t.hold((fw.est.x, fw.est.y, fw.est.z), self.yaw)
                return
            t.xy = t.z = "vel"
            t.vel_ned = tuple(self.vel)
            t.accel_ne = (0.0, 0.0)
            t.yaw, t.yaw_rate = self.yaw, 0.0


def path_at_end(fw, path) -> bool:
    """``path`` is at its end as advance() leaves it there (advancing it gives its end again) and the
    position targets are what it gives."""
    if path is None or not (path.arrived() and path.s == path.length and path.v == path.end_speed
                            and path.a == 0.0 and path.accel == (0.0, 0.0, 0.0)):
        return False                      # (not yet the state advance() leaves at the end)
    t, u, v = fw.targets, path.unit, path.v
    return (t.xy == "pos" and t.z == "pos" and t.pos_ned == path.end and t.accel_ne == (0.0, 0.0)
            and t.vel_ned == (u[0] * v, u[1] * v, u[2] * v))


def path_in_core(fw, path, heading_settled: bool):
    """``path``, when the flight core may fly it for a mode (:meth:`Mode.core_path`): flying, position targets
    from it, the heading settled (the mode's run leaves it as it is), not yet at its end; else None."""
    t = fw.targets
    if path is None or not heading_settled or fw.land_complete or t.xy != "pos" or t.z != "pos" or path.near_end():
        return None
    return path


class YawControl:
    """Heading for the autonomous modes: hold, a fixed target (at a rate), a rate, or face the travel."""

    yaw_mode = "hold"          # hold | fixed | rate | face | roi
    yaw_target = 0.0
    yaw_rate = 0.0
    roi_ne = (0.0, 0.0)        # the region of interest to face [m], local NE from the origin

    def set_yaw(self, fw, yaw: float, rate: float = 0.0) -> None:
        """CONDITION_YAW: turn to ``yaw`` [rad] (at ``rate`` [rad/s] if > 0)."""
        self.yaw_mode, self.yaw_target, self.yaw_rate = "fixed", wrap_pi(yaw), abs(rate)

    def set_roi(self, fw, roi_ne: tuple[float, float] | None) -> None:
        """DO_SET_ROI_LOCATION: keep facing ``roi_ne`` (None: DO_SET_ROI_NONE, hold the heading)."""
        if roi_ne is None:
            if self.yaw_mode == "roi":
                self.yaw_mode, self.yaw_target = "hold", fw.targets.yaw
            return
        self.yaw_mode, self.roi_ne, self.yaw_rate = "roi", tuple(roi_ne), 0.0

    def _set_yaw(self, fw, yaw, yaw_rate, start, end) -> None:
        if yaw is None and yaw_rate is None and self.yaw_mode == "roi":
            return                                      # as ArduCopter: a region of interest outlasts new targets
        if yaw is not None:
            self.yaw_mode, self.yaw_target, self.yaw_rate = "fixed", wrap_pi(yaw), 0.0
        elif yaw_rate is not None:
            self.yaw_mode, self.yaw_target, self.yaw_rate = "rate", fw.est.yaw, yaw_rate
        elif start is not None and fw.params["WP_YAW_BEHAVIOR"] in (1, 2):
            self.yaw_mode, self.yaw_target = "fixed", _face(fw, start, end, fw.targets.yaw)
            self.yaw_rate = 0.0
        elif fw.params["WP_YAW_BEHAVIOR"] == 3 and start is not None:
            self.yaw_mode = "face"
        elif self.yaw_mode in ("rate", "face"):
            self.yaw_mode, self.yaw_target = "hold", fw.est.yaw

    def _yaw_quiet(self, fw, moving: bool) -> bool:
        """:meth:`_run_yaw` would leave the heading targets as they are (``moving``: along a path)."""
        t = fw.targets
        if self.yaw_mode == "hold":
            return True
        if t.yaw_rate != 0.0:
            return False
        if self.yaw_mode == "fixed":
            return t.yaw == self.yaw_target
        return self.yaw_mode == "face" and not moving and math.hypot(t.vel_ned[0], t.vel_ned[1]) <= 1.0

    def _run_yaw(self, fw, dt: float) -> None:
        t = fw.targets
        if self.yaw_mode == "fixed":
            if self.yaw_rate > 0.0:
                err = wrap_pi(self.yaw_target - t.yaw)
                step = self.yaw_rate * dt
                t.yaw = wrap_pi(t.yaw + max(-step, min(step, err)))
            else:
                t.yaw = self.yaw_target
            t.yaw_rate = 0.0
        elif self.yaw_mode == "rate":
            t.yaw = wrap_pi(t.yaw + self.yaw_rate * dt)
            t.yaw_rate = self.yaw_rate
        elif self.yaw_mode == "face":
            vn, ve = t.vel_ned[0], t.vel_ned[1]
            if math.hypot(vn, ve) > 1.0:
                t.yaw = math.atan2(ve, vn)
            t.yaw_rate = 0.0
        elif self.yaw_mode == "roi":
            dn, de = self.roi_ne[0] - fw.est.x, self.roi_ne[1] - fw.est.y
            if math.hypot(dn, de) > 1.0:                # right above it the bearing means nothing: keep it
                t.yaw = math.atan2(de, dn)
            t.yaw_rate = 0.0


class Guided(YawControl, Mode):
    """GUIDED (4): targets from the ground station (position, velocity, acceleration, attitude)."""

    number, name, allows_arming, autonomous = 4, "GUIDED", True, True
    no_gps = False

    def __init__(self) -> None:
        self.sub = "idle"
        self.path: StraightLinePath | None = None
        self.target_pos = (0.0, 0.0, 0.0)
        self.target_vel = (0.0, 0.0, 0.0)
        self.target_accel = (0.0, 0.0, 0.0)
        self.yaw_mode = "hold"         # hold | fixed | rate | face | roi
        self.yaw_target = 0.0
        self.yaw_rate = 0.0
        self.last_update_us = 0
        self.takeoff_alt = 0.0
        self.stopper: _Stopper | None = None
        self.attitude = (0.0, 0.0, 0.0)
        self.attitude_rates: tuple | None = None
        self.climb_rate = 0.0

    def enter(self, fw) -> str | None:
        fw.reset_nav_speeds()
        self.yaw_mode, self.yaw_target, self.yaw_rate = "hold", fw.est.yaw, 0.0
        self._hold_here(fw)
        return None

    def _hold_here(self, fw) -> None:
        self.sub = "hold"
        self.path = None
        self.target_pos = (fw.est.x, fw.est.y, fw.est.z)
        fw.targets.hold(self.target_pos, fw.est.yaw)

    def pause(self, fw) -> bool:
        """ModeGuided::pause: a path slows to a stop on its line; any other target is held where it is."""
        if self.path is not None:
            self.path.paused = True
        elif self.sub not in ("hold", "raw"):
            self._hold_here(fw)
        return True

    def resume(self, fw) -> bool:
        if self.path is None or not self.path.paused:
            return False
        self.path.paused = False
        return True

    # --- requests from the ground station (validated by the caller) -----------------
    def start_takeoff(self, fw, alt_above_home: float) -> str | None:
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
        self.sub = "takeoff"
        self.yaw_mode, self.yaw_target = "fixed", fw.est.yaw
        self.target_pos = end
        self.path = StraightLinePath(start, end, *fw.nav_speeds())
        fw.statustext(6, f"Takeoff to {alt_above_home:.1f} m")
        return None

    def set_position(self, fw, pos_ned, yaw: float | None = None, yaw_rate: float | None = None,
                     vel_ned=None) -> str | None:
        """Fly to ``pos_ned`` along a shaped path, or (with ``vel_ned``) track a moving position.

        Returns why the target is refused (outside an enabled fence, as ArduCopter's set_destination), else None.
        """
        why = fw.fence_refuses(pos_ned)
        if why:
            return why
        start = (fw.targets.pos_ned if self.sub == "pos" and self.path is not None and not self.path.done
                 else (fw.est.x, fw.est.y, fw.est.z))
        self.target_pos = tuple(pos_ned)
        self._set_yaw(fw, yaw, yaw_rate, start, self.target_pos)
        self.last_update_us = fw.time_us
        if vel_ned is None:
            self.sub = "pos"
            self.target_vel = (0.0, 0.0, 0.0)
            self.path = StraightLinePath(start, self.target_pos, *fw.nav_speeds(),
                                         initial_speed=speed_towards(fw, start, self.target_pos))
        else:
            self.sub = "posvel"
            self.target_vel = tuple(vel_ned)
            self.path = None
        return None

    def set_raw(self, fw, pos_ned, yaw: float, vel_ned=(0.0, 0.0, 0.0)) -> None:
        """Hand a position target to the controller as it is, without path shaping (experiments)."""
        self.sub = "raw"
        self.path = None
        self.target_pos = tuple(pos_ned)
        self.yaw_mode, self.yaw_target, self.yaw_rate = "fixed", wrap_pi(yaw), 0.0
        t = fw.targets
        t.hold(pos_ned, yaw)
        t.vel_ned = tuple(vel_ned)

    def set_velocity(self, fw, vel_ned, accel_ned=None, yaw: float | None = None,
                     yaw_rate: float | None = None) -> None:
        self.target_vel = tuple(vel_ned) if vel_ned is not None else (fw.est.vx, fw.est.vy, fw.est.vz)
        self.target_accel = tuple(accel_ned) if accel_ned is not None else (0.0, 0.0, 0.0)
        self.sub = "vel"
        self.path = None
        self._set_yaw(fw, yaw, yaw_rate, None, None)
        self.last_update_us = fw.time_us

    def set_attitude(self, fw, roll: float, pitch: float, yaw: float, climb_rate: float,
                     body_rates: tuple | None = None) -> None:
        self.attitude = (roll, pitch, yaw)
        self.attitude_rates = body_rates
        self.climb_rate = climb_rate
        self.sub = "angle"
        self.path = None
        self.last_update_us = fw.time_us

    # --- the 100 Hz loop ------------------------------------------------------------
    def quiet(self, fw) -> bool:
        """On the ground (but for an angle target that climbs), a raw target, or a hold whose targets are
        written already with a settled heading: run() would write what is there."""
        if fw.land_complete:
            return not (fw.armed and self.sub == "angle" and self.climb_rate > 0.0)
        if self.sub == "raw":
            return True
        t = fw.targets
        if self.sub == "hold":
            if not t.holds(self.target_pos, t.yaw):
                return False
        elif self.sub != "pos" or not path_at_end(fw, self.path):
            return False
        return self._yaw_quiet(fw, False)

    def core_path(self, fw):
        """Flying a position target's or a takeoff's path (run() would only advance it until its end)."""
        if self.sub not in ("pos", "takeoff"):
            return None
        return path_in_core(fw, self.path, self._yaw_quiet(fw, True))

    def run(self, fw, dt: float) -> None:
        t = fw.targets
        if fw.land_complete:
            if not (fw.armed and self.sub == "angle" and self.climb_rate > 0.0):
                return
            fw.land_complete = False           # as ArduCopter's angle control: a climb rate takes off
        timeout_us = int(fw.params["GUID_TIMEOUT"] * 1e6)
        stale = fw.time_us - self.last_update_us > timeout_us
        if self.sub == "angle" and stale and self.no_gps:
            # nothing to brake against without a position: level out and stop climbing, as GUIDED_NOGPS
            self.set_attitude(fw, 0.0, 0.0, self.attitude[2], 0.0)
            stale = False
        if self.sub in ("vel", "posvel", "angle") and stale:
            self.sub = "stopping"
            self.stopper = _Stopper(fw, fw.params["BRAKE_DECEL"] * 0.01)
        if self.sub == "stopping":
            self.stopper.run(fw, dt)
            if self.stopper.stopped:
                self.sub = "hold"
                self.target_pos = t.pos_ned
            return
        if self.sub in ("takeoff", "pos"):
            pos, vel = self.path.advance(dt)
            t.xy = t.z = "pos"
            t.pos_ned, t.vel_ned, t.accel_ne = pos, vel, self.path.accel[:2]
            if self.sub == "takeoff" and self.path.done and abs(fw.est.z - self.target_pos[2]) < 0.1:
                self.sub = "hold"
                fw.statustext(6, "Takeoff complete")
        elif self.sub == "posvel":
            v = self.target_vel
            self.target_pos = tuple(p + vi * dt for p, vi in zip(self.target_pos, v))
            t.xy = t.z = "pos"
            t.pos_ned, t.vel_ned, t.accel_ne = self.target_pos, v, (0.0, 0.0)
        elif self.sub == "vel":
            # an acceleration target moves the velocity target (kinematically, as ArduCopter's set_accel)
            a = self.target_accel
            if a != (0.0, 0.0, 0.0):
                self.target_vel = tuple(v + ai * dt for v, ai in zip(self.target_vel, a))
            t.xy = t.z = "vel"
            t.vel_ned = self.target_vel
            t.accel_ne = a[:2]
        elif self.sub == "angle":
            roll, pitch, yaw = self.attitude
            yaw_rate = 0.0
            if self.attitude_rates is not None:
                p, q, r = self.attitude_rates
                roll, pitch, yaw = roll + p * dt, pitch + q * dt, wrap_pi(yaw + r * dt)
                self.attitude = (roll, pitch, yaw)
                yaw_rate = r                  # fed forward, as ArduCopter's body-rate input
            lean = math.radians(fw.params["ANGLE_MAX"] * 0.01)
            t.xy, t.z = "angle", "vel"
            t.roll, t.pitch = max(-lean, min(lean, roll)), max(-lean, min(lean, pitch))
            t.vel_ned = (0.0, 0.0, -self.climb_rate)
            t.yaw, t.yaw_rate = yaw, yaw_rate
            return
        elif self.sub == "raw":
            return
        else:  # hold
            t.hold(self.target_pos, t.yaw)
        self._run_yaw(fw, dt)

    def landed_state(self, fw) -> int:
        if fw.armed and self.sub == "takeoff":
            return LANDED_TAKEOFF
        return super().landed_state(fw)


class GuidedNoGPS(Guided):
    """GUIDED_NOGPS (20): attitude targets only (SET_ATTITUDE_TARGET, thrust as climb rate); on entry and
    when the targets stop coming (GUID_TIMEOUT) it holds level with no climb.  Position and velocity
    targets and NAV_TAKEOFF are refused, as in ArduCopter."""

    number, name = 20, "GUIDED_NOGPS"
    no_gps = True
    requires_position = False

    def enter(self, fw) -> str | None:
        super().enter(fw)
        self.set_attitude(fw, 0.0, 0.0, fw.est.yaw, 0.0)
        return None


def descend(fw, hold_xy, dt: float) -> None:
    """Descend over ``hold_xy`` at LAND_SPEED_HIGH / WPNAV_SPEED_DN, then LAND_SPEED below LAND_ALT_LOW."""
    t = fw.targets
    high, low_alt, slow = descent_speeds(fw.params)
    t.xy, t.z = "pos", "vel"
    t.pos_ned = (hold_xy[0], hold_xy[1], fw.est.z)
    t.vel_ned = (0.0, 0.0, core.descent_speed(fw.home_ned[2] - fw.est.z, high, low_alt, slow))
    t.accel_ne = (0.0, 0.0)


def descent_in_core(fw, hold_xy, heading_settled: bool):
    """A :class:`Descent` over ``hold_xy`` when the flight core may fly it for a mode (:meth:`Mode.core_path`):
    flying, descending there already (the mode's run wrote its targets), the heading settled; else None."""
    t = fw.targets
    if (not heading_settled or fw.land_complete or t.xy != "pos" or t.z != "vel" or t.accel_ne != (0.0, 0.0)
            or t.pos_ned[0] != hold_xy[0] or t.pos_ned[1] != hold_xy[1] or t.vel_ned[0] != 0.0
            or t.vel_ned[1] != 0.0):
        return None
    return Descent((hold_xy[0], hold_xy[1]))


class Land(Mode):
    """LAND (9): descend where we are, detect touchdown, disarm."""

    number, name = 9, "LAND"
    requires_position = False     # lands where it is, level (ArduCopter's land_run_vertical_control)
    idle_when_landed = True

    def enter(self, fw) -> str | None:
        self.hold_xy = (fw.est.x, fw.est.y)
        fw.targets.yaw = fw.est.yaw
        if fw.armed and not fw.land_complete:
            fw.statustext(6, "Landing")
        return None

    def core_path(self, fw):
        return descent_in_core(fw, self.hold_xy, True)

    def run(self, fw, dt: float) -> None:
        if fw.land_complete:
            if fw.armed:
                fw.disarm("Landed")
            return
        descend(fw, self.hold_xy, dt)

    def landed_state(self, fw) -> int:
        if fw.armed and not fw.land_complete:
            return LANDED_LANDING
        return LANDED_ON_GROUND


class _Returning(Mode):
    """What RTL and SMART_RTL share at the end of the way back: land over ``self.dest`` (stage "land") or
    hold the end of the last path, and report LANDING while landing."""

    idle_when_landed = True

    stage = "idle"
    dest = (0.0, 0.0)
    path = None
    yaw = 0.0

    path_stages: tuple[str, ...] = ()    # the stages in which run() flies ``self.path`` facing ``self.yaw``

    def quiet(self, fw) -> bool:
        """Landed and disarmed, or holding the end of the way back (RTL_ALT_FINAL) where it holds already."""
        if super().quiet(fw):
            return True
        return (self.stage == "hold" and not fw.land_complete and self.path is not None
                and fw.targets.holds(self.path.end, self.yaw))

    def core_path(self, fw):
        """A leg of the way back (run() advances it until its end), or the landing descent."""
        if self.stage == "land":
            return descent_in_core(fw, self.dest, True)
        if self.stage not in self.path_stages:
            return None
        t = fw.targets
        return path_in_core(fw, self.path, t.yaw == self.yaw and t.yaw_rate == 0.0)

    def _land_or_hold(self, fw, dt: float) -> None:
        if self.stage == "land":
            descend(fw, self.dest, dt)
        else:
            fw.targets.hold(self.path.end, self.yaw)

    def landed_state(self, fw) -> int:
        if fw.armed and not fw.land_complete and self.stage == "land":
            return LANDED_LANDING
        return super().landed_state(fw)


class RTL(_Returning):
    """RTL (6): climb to RTL_ALT, return home at WPNAV_SPEED (RTL_SPEED), loiter, descend, land, disarm."""

    number, name, autonomous = 6, "RTL", True
    path_stages = ("climb", "return", "final")

    def enter(self, fw) -> str | None:
        fw.reset_nav_speeds()
        p = fw.params
        alt_now = fw.home_ned[2] - fw.est.z
        # home, or the nearest rally point (at its altitude if that is higher), as ArduCopter's return target
        self.dest, rally_alt, where = fw.rtl_destination()
        self.return_alt = max(alt_now, p["RTL_ALT"] * 0.01, rally_alt)
        self.final_alt = p["RTL_ALT_FINAL"] * 0.01
        self.stage = "climb"
        self.yaw = fw.est.yaw
        start = (fw.est.x, fw.est.y, fw.est.z)
        self.path = StraightLinePath(start, (start[0], start[1], fw.home_ned[2] - self.return_alt),
                                     *fw.nav_speeds())
        self.loiter_until_us = 0
        if fw.armed and not fw.land_complete:
            fw.statustext(6, f"RTL: returning {'home' if where == 'home' else 'to ' + where}")
        return None

    def quiet(self, fw) -> bool:
        """As :class:`_Returning`, and loitering over home where it loiters already, until RTL_LOIT_TIME is up."""
        if super().quiet(fw):
            return True
        return (self.stage == "loiter" and not fw.land_complete and fw.time_us < self.loiter_until_us
                and fw.targets.holds(self.path.end, self.yaw))

    def quiet_until_us(self, fw) -> int:
        return self.loiter_until_us if self.stage == "loiter" else NEVER_US

    def _speeds(self, fw):
        xy, up, dn, acc_xy, acc_z = fw.nav_speeds()
        rtl = fw.params["RTL_SPEED"] * 0.01
        return (rtl or xy), up, dn, acc_xy, acc_z

    def run(self, fw, dt: float) -> None:
        t = fw.targets
        if fw.land_complete:
            if fw.armed and self.stage == "land":
                fw.disarm("Landed")
            return
        home = fw.home_ned
        dest = self.dest
        if self.stage in ("climb", "return", "final"):
            pos, vel = self.path.advance(dt)
            t.xy = t.z = "pos"
            t.pos_ned, t.vel_ned, t.accel_ne = pos, vel, self.path.accel[:2]
            t.yaw = self.yaw
            t.yaw_rate = 0.0
            if self.path.done:
                if self.stage == "climb":
                    self.stage = "return"
                    here = self.path.end
                    goal = (dest[0], dest[1], here[2])
                    self.path = StraightLinePath(here, goal, *self._speeds(fw))
                    if fw.params["WP_YAW_BEHAVIOR"] == 1:
                        self.yaw = _face(fw, here, goal, self.yaw)
                elif self.stage == "return":
                    self.stage = "loiter"
                    self.loiter_until_us = fw.time_us + int(fw.params["RTL_LOIT_TIME"]) * 1000
                elif self.stage == "final":
                    self.stage = "hold"
        elif self.stage == "loiter":
            t.hold(self.path.end, self.yaw)
            if fw.time_us >= self.loiter_until_us:
                if self.final_alt > 0.0:
                    self.stage = "final"
                    here = self.path.end
                    self.path = StraightLinePath(here, (dest[0], dest[1], home[2] - self.final_alt),
                                                 *fw.nav_speeds())
                else:
                    self.stage = "land"
                    fw.statustext(6, "RTL: landing")
        else:
            self._land_or_hold(fw, dt)


class Brake(Mode):
    """BRAKE (17): stop as fast as BRAKE_DECEL allows and hold the position."""

    idle_when_landed = True

    number, name, autonomous = 17, "BRAKE", True

    def enter(self, fw) -> str | None:
        self.stopper = _Stopper(fw, fw.params["BRAKE_DECEL"] * 0.01)
        return None

    def run(self, fw, dt: float) -> None:
        if fw.land_complete:
            return
        self.stopper.run(fw, dt)
        if self.stopper.stopped:
            fw.targets.hold(fw.targets.pos_ned, self.stopper.yaw)


#: ArduCopter mode numbers that exist in ArduCopter but are not provided here yet.
ARDUCOPTER_MODES = {0: "STABILIZE", 1: "ACRO", 2: "ALT_HOLD", 3: "AUTO", 4: "GUIDED", 5: "LOITER", 6: "RTL",
                    7: "CIRCLE", 9: "LAND", 11: "DRIFT", 13: "SPORT", 14: "FLIP", 15: "AUTOTUNE",
                    16: "POSHOLD", 17: "BRAKE", 18: "THROW", 19: "AVOID_ADSB", 20: "GUIDED_NOGPS",
                    21: "SMART_RTL", 22: "FLOWHOLD", 23: "FOLLOW", 24: "ZIGZAG", 25: "SYSTEMID",
                    26: "AUTOROTATE", 27: "AUTO_RTL", 28: "TURTLE"}


def make_modes() -> dict[int, Mode]:
    return {m.number: m for m in (Guided(), GuidedNoGPS(), Land(), RTL(), Brake())}
