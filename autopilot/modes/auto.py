"""AUTO (3): fly the stored flight plan, as ArduCopter's ModeAuto and AP_Mission do.

Execution follows AP_Mission: one navigation command is active at a time;
the DO and CONDITION commands that follow it run once it has started, a
CONDITION command holding back the DO commands after it until it is
satisfied (CONDITION_DELAY does not delay the flight, as in ArduPilot).
DO_JUMP is resolved while looking for the next navigation command, with its
repeat count.  MISSION_ITEM_REACHED is sent as each navigation command
completes, and MISSION_CURRENT follows the active one.

Landed and armed in AUTO, the mission starts on MISSION_START, with
AUTO_OPTIONS bit 1, or once the pilot raises the throttle (ArduCopter's
auto-armed rule); already flying, it starts at once.
"""

from __future__ import annotations

import math
from enum import Enum

from pymavlink.dialects.v20 import ardupilotmega as mavlink

from autopilot.attitude import wrap_pi
from autopilot.control import XY, Z
from autopilot.geo import Location
from autopilot.hal import Vec3
from autopilot.mission import COMMAND_TYPES, INERT_DO_COMMANDS, MISSION, MissionItem, position_ned
from autopilot.modes.base import (
    IDLE,
    LANDED_LANDING,
    LANDED_TAKEOFF,
    RUN_NOW,
    AutoYaw,
    Mode,
    ModeVehicle,
    ModeWake,
    YawControl,
    descend,
    descent_in_core,
    fly_in_core,
    path_at_end,
    path_in_core,
    speed_towards,
)
from autopilot.modes.numbers import ModeNumber
from autopilot.modes.rtl import RTL, ReturnStage
from autopilot.navigation import SPEED_KINDS, CirclePath, NavSpeeds, StraightLinePath, component_limit
from autopilot.severity import SEV_INFO, SEV_WARNING

c = mavlink


AUTO_OPTION_ALLOW_ARMING = 1


AUTO_OPTION_TAKEOFF_WITHOUT_THROTTLE = 2


class AutoStage(Enum):
    """What the active navigation command has AUTO do (ArduCopter's ModeAuto::SubMode)."""
    IDLE = "idle"            # no command started yet
    TAKEOFF = "takeoff"      # NAV_TAKEOFF (SubMode::TAKEOFF)
    FLY = "fly"              # NAV_WAYPOINT, SPLINE, LOITER_TIME / UNLIM's way there (SubMode::WP)
    TO_CIRCLE = "to_circle"  # NAV_LOITER_TURNS: to the circle's edge (SubMode::CIRCLE_MOVE_TO_EDGE)
    CIRCLE = "circle"        # NAV_LOITER_TURNS: circling (SubMode::CIRCLE)
    TO_LAND = "to_land"      # NAV_LAND with a position: there first (SubMode::LAND's horizontal stage)
    LAND = "land"            # NAV_LAND's descent (SubMode::LAND)
    RTL = "rtl"              # NAV_RETURN_TO_LAUNCH, flown as RTL (SubMode::RTL)
    DONE = "done"            # the mission ended


class Auto(YawControl, Mode):
    number = ModeNumber.AUTO
    is_autopilot = True

    def __init__(self) -> None:
        self.nav: MissionItem | None = None
        self.stage = AutoStage.IDLE
        self.path: StraightLinePath | None = None
        self.started = False
        self.complete = False
        self.jumps: dict[int, int] = {}
        self.pending: list[MissionItem] = []        # DO / CONDITION commands before the active nav command
        self.condition: tuple[str, float] | None = None
        self.hold_until_us = 0
        self.rtl: RTL | None = None
        self.circle: CirclePath | None = None        # NAV_LOITER_TURNS: the circle, once at its edge
        self.circle_center = (0.0, 0.0, 0.0)
        self.circle_radius = self.circle_angle = 0.0
        self.target = (0.0, 0.0, 0.0)

    def arming_allowed(self, fw: ModeVehicle) -> bool:
        return bool(int(fw.params["AUTO_OPTIONS"]) & AUTO_OPTION_ALLOW_ARMING)

    def items(self, fw: ModeVehicle) -> list[MissionItem]:
        return fw.missions.items[MISSION]

    def enter(self, fw: ModeVehicle) -> str | None:
        if not fw.missions.flight_items():
            return ""                   # ModeAuto::init fails silently: "Mode change to AUTO failed: init failed"
        if fw.armed and fw.land_complete and not fw.missions.starts_with_takeoff():
            return "Auto: Missing Takeoff Cmd"          # ModeAuto::init: armed on the ground, no takeoff first
        fw.reset_nav_speeds()
        self.jumps = {}
        self.complete = False
        self.started = False
        self.nav = None
        self.stage = AutoStage.IDLE
        self.path = None
        self.rtl = None
        self.pending, self.condition = [], None
        self.yaw_mode, self.yaw_target, self.yaw_rate = AutoYaw.HOLD, fw.est.yaw, 0.0
        fw.targets.hold((fw.est.x, fw.est.y, fw.est.z), fw.est.yaw)
        self.target = (fw.est.x, fw.est.y, fw.est.z)
        if fw.flying:
            self.start(fw)
        return None

    def start(self, fw: ModeVehicle, first: int | None = None) -> None:
        """Begin (or restart) at the current mission item."""
        self.started = True
        self.complete = False
        seq = first if first is not None else max(fw.missions.first_seq(), fw.missions.current)
        self._begin_nav_from(fw, seq)

    # --- locating items ---------------------------------------------------------------
    def _location(self, fw: ModeVehicle, item: MissionItem) -> tuple[float, float, float]:
        """NED target of a positional item; latitude/longitude 0 means 'here', as in ArduPilot."""
        return position_ned(item, fw.origin, fw.home, fw.home_ned, (fw.est.x, fw.est.y), fw.est.z)

    def _next_nav_seq(self, fw: ModeVehicle, seq: int) -> tuple[int | None, list[MissionItem]]:
        """The next navigation command at or after ``seq`` (following DO_JUMPs) and the commands before it."""
        items = self.items(fw)
        between: list[MissionItem] = []
        guard = 0
        while 0 <= seq < len(items) and guard < 10000:
            guard += 1
            item = items[seq]
            if item.command == c.MAV_CMD_DO_JUMP:
                repeats = int(item.param2)
                done = self.jumps.get(seq, 0)
                if repeats < 0 or done < repeats:
                    self.jumps[seq] = done + 1
                    seq = int(item.param1)
                    continue
                seq += 1
                continue
            if item.is_nav:
                return seq, between
            between.append(item)
            seq += 1
        return None, between

    # --- running commands ----------------------------------------------------------------
    def _begin_nav_from(self, fw: ModeVehicle, seq: int) -> None:
        """Start the next navigation command at or after ``seq``.

        As AP_Mission: the DO / CONDITION commands between the previous navigation command and this one
        start with this one -- that is, once the previous one has completed (a DO_SET_SERVO after a waypoint
        acts on arrival there); those before the first navigation command start with the mission.
        """
        nav_seq, between = self._next_nav_seq(fw, seq)
        if nav_seq is None:
            for item in between:                 # after the last navigation command: run, then finish
                if item.command not in (c.MAV_CMD_CONDITION_DELAY, c.MAV_CMD_CONDITION_YAW):
                    self._do(fw, item)
            self._finish(fw)
            return
        self.nav = self.items(fw)[nav_seq]
        fw.missions.current = nav_seq
        self.pending = list(between)
        self.condition = None
        self._start_nav(fw, self.nav)
        self._run_commands(fw)

    @staticmethod
    def _command_started(fw: ModeVehicle, item: MissionItem) -> None:
        """AP_Mission::start_command's text and Copter's CMD record, as each command starts."""
        fw.statustext(SEV_INFO, f"Mission: {item.seq} {COMMAND_TYPES.get(item.command, '?')}")
        fw.logger.mission_command(fw, item)

    def _start_nav(self, fw: ModeVehicle, item: MissionItem) -> None:
        self._command_started(fw, item)
        cmd = item.command
        here = (fw.est.x, fw.est.y, fw.est.z)
        start = fw.targets.pos_ned if self.path is not None and not fw.land_complete else here
        if cmd == c.MAV_CMD_NAV_TAKEOFF:
            alt = item.z if item.frame not in (c.MAV_FRAME_GLOBAL_INT, c.MAV_FRAME_GLOBAL) \
                else item.z - fw.home.alt_amsl
            goal_d = fw.home_ned[2] - alt
            self.target = (here[0], here[1], min(goal_d, here[2]))
            self.stage = AutoStage.TAKEOFF
            if fw.land_complete:
                fw.land_complete = False
            self.path = StraightLinePath(here, self.target, *fw.nav_speeds())
            self.yaw_mode, self.yaw_target = AutoYaw.FIXED, fw.est.yaw
        elif cmd == c.MAV_CMD_NAV_RETURN_TO_LAUNCH:
            self.stage = AutoStage.RTL
            self.rtl = RTL()
            self.rtl.enter(fw)
        elif cmd == c.MAV_CMD_NAV_LAND:
            if item.x == 0 and item.y == 0:
                self.stage = AutoStage.LAND
                self.land_xy = (here[0], here[1])
            else:
                goal = self._location(fw, item)
                self.target = (goal[0], goal[1], here[2])
                self.stage = AutoStage.TO_LAND
                self.path = StraightLinePath(start, self.target, *fw.nav_speeds())
                self._set_yaw(fw, None, None, start, self.target)
        elif cmd == c.MAV_CMD_NAV_LOITER_TURNS:
            # as ArduCopter: fly to the nearest point of the circle's edge, then go round param1 times
            center = self._location(fw, item)
            radius = abs(item.param3) or fw.params.scaled("CIRCLE_RADIUS")
            dn, de = here[0] - center[0], here[1] - center[1]
            self.circle_angle = math.atan2(de, dn) if math.hypot(dn, de) > 0.1 else fw.est.yaw + math.pi
            self.circle_center, self.circle_radius = center, radius
            self.target = (center[0] + radius * math.cos(self.circle_angle),
                           center[1] + radius * math.sin(self.circle_angle), center[2])
            self.stage = AutoStage.TO_CIRCLE
            self.path = StraightLinePath(start, self.target, *fw.nav_speeds())
            self._set_yaw(fw, None, None, start, self.target)
        else:   # waypoint, spline waypoint, loiter time, loiter unlimited
            self.target = self._location(fw, item)
            self.stage = AutoStage.FLY
            speed = speed_towards(fw, start, self.target)
            speeds: NavSpeeds = fw.nav_speeds()
            self.path = StraightLinePath(start, self.target, *speeds, initial_speed=speed,
                                         end_speed=self._corner_speed(fw, item, start, self.target))
            yaw = item.param4 if cmd in (c.MAV_CMD_NAV_WAYPOINT, c.MAV_CMD_NAV_SPLINE_WAYPOINT) else math.nan
            if math.isfinite(yaw) and yaw != 0.0:
                self.yaw_mode, self.yaw_target, self.yaw_rate = AutoYaw.FIXED, wrap_pi(math.radians(yaw)), 0.0
            else:
                self._set_yaw(fw, None, None, start, self.target)
        self.hold_until_us = 0

    def _corner_speed(self, fw: ModeVehicle, item: MissionItem, start: Vec3, end: Vec3) -> float:
        """Speed to pass a waypoint at: the cruise speed times the cosine of the turn onto the next leg,
        when the next navigation command is a waypoint flown through (no hold); otherwise stop."""
        if item.command not in (c.MAV_CMD_NAV_WAYPOINT, c.MAV_CMD_NAV_SPLINE_WAYPOINT) or item.param1 > 0:
            return 0.0
        saved = dict(self.jumps)
        nxt, _ = self._next_nav_seq(fw, item.seq + 1)
        self.jumps = saved                       # only looking ahead: do not count the jump
        if nxt is None:
            return 0.0
        nxt_item = self.items(fw)[nxt]
        if nxt_item.command not in (c.MAV_CMD_NAV_WAYPOINT, c.MAV_CMD_NAV_SPLINE_WAYPOINT):
            return 0.0
        after = self._location(fw, nxt_item)
        a = [e - s for s, e in zip(start, end)]
        b = [n - e for e, n in zip(end, after)]
        na, nb = math.sqrt(sum(v * v for v in a)), math.sqrt(sum(v * v for v in b))
        if na < 1e-6 or nb < 1e-6:
            return 0.0
        cos_turn = sum(x * y for x, y in zip(a, b)) / (na * nb)
        return fw.nav_speeds()[0] * max(0.0, cos_turn) ** 2

    def _do(self, fw: ModeVehicle, item: MissionItem) -> None:
        self._command_started(fw, item)
        cmd = item.command
        if cmd in INERT_DO_COMMANDS:
            return                                   # markers, and what acts on hardware this vehicle lacks
        if cmd == c.MAV_CMD_DO_CHANGE_SPEED:
            kind = SPEED_KINDS.get(int(item.param1))
            if kind and item.param2 > 0:
                fw.set_nav_speed(kind, item.param2)
                if self.path is not None and kind == "xy":
                    xy, up, dn, _, _ = fw.nav_speeds()
                    self.path.speed_max = component_limit(self.path.unit, xy, up, dn)
        elif cmd == c.MAV_CMD_DO_SET_HOME:
            if item.param1 == 1:
                fw.set_home(fw.location())
            else:
                fw.set_home(Location(item.x * 1e-7, item.y * 1e-7, item.z))
        elif cmd == c.MAV_CMD_DO_SET_SERVO:
            why = fw.set_servo(int(item.param1), int(item.param2))
            if why:
                fw.statustext(SEV_WARNING, f"Mission: {why}")
        elif cmd == c.MAV_CMD_DO_SET_RELAY:
            why = fw.set_relay(int(item.param1), item.param2 == 1.0)
            if why:
                fw.statustext(SEV_WARNING, f"Mission: {why}")
        elif cmd == c.MAV_CMD_DO_REPEAT_SERVO:
            why = fw.repeat_servo(int(item.param1), int(max(0.0, min(65535.0, item.param2))), int(item.param3),
                                  max(0.0, item.param4))
            if why:
                fw.statustext(SEV_WARNING, f"Mission: {why}")
        elif cmd == c.MAV_CMD_DO_REPEAT_RELAY:
            why = fw.repeat_relay(int(item.param1), int(item.param2), max(0.0, item.param3))
            if why:
                fw.statustext(SEV_WARNING, f"Mission: {why}")
        elif cmd == c.MAV_CMD_DO_SET_ROI_NONE or (cmd == c.MAV_CMD_DO_SET_ROI and item.param1 == c.MAV_ROI_NONE):
            self.set_roi(fw, None)
        elif cmd in (c.MAV_CMD_DO_SET_ROI_LOCATION, c.MAV_CMD_DO_SET_ROI):
            if item.x == 0 and item.y == 0:                # as ArduCopter: no location means no ROI
                self.set_roi(fw, None)
            else:
                self.set_roi(fw, self._location(fw, item)[:2])

    def _start_condition(self, fw: ModeVehicle, item: MissionItem) -> None:
        self._command_started(fw, item)
        if item.command == c.MAV_CMD_CONDITION_DELAY:
            self.condition = ("delay", fw.time_us + int(item.param1 * 1e6))
        elif item.command == c.MAV_CMD_CONDITION_YAW:
            angle, rate, direction, relative = item.param1, item.param2, item.param3, item.param4
            yaw = fw.est.yaw + (-1 if direction < 0 else 1) * math.radians(angle) if relative else math.radians(angle)
            self.yaw_mode, self.yaw_target, self.yaw_rate = AutoYaw.FIXED, wrap_pi(yaw), math.radians(rate) if rate > 0 else 0
            self.condition = ("yaw", wrap_pi(yaw))

    def _run_commands(self, fw: ModeVehicle) -> None:
        """DO / CONDITION commands started with the active nav command, a condition gating those after it."""
        while True:
            if self.condition is not None:
                kind, value = self.condition
                if kind == "delay" and fw.time_us < value:
                    return
                if kind == "yaw" and abs(wrap_pi(value - fw.est.yaw)) > math.radians(2.0):
                    return
                self.condition = None
            if not self.pending:
                return
            item = self.pending.pop(0)
            if item.command in (c.MAV_CMD_CONDITION_DELAY, c.MAV_CMD_CONDITION_YAW):
                self._start_condition(fw, item)
            else:
                self._do(fw, item)

    def _run_circle(self, fw: ModeVehicle, item: MissionItem, dt: float) -> None:
        circle = self.circle
        assert circle is not None, "circling without a circle"
        (n, e), vel, accel = circle.advance(dt)
        t = fw.targets
        t.xy, t.z = XY.POS, Z.POS
        t.pos_ned, t.vel_ned, t.accel_ne = (n, e, self.circle_center[2]), (vel[0], vel[1], 0.0), accel
        t.yaw = wrap_pi(circle.heading)                  # facing the centre
        t.yaw_rate = circle.rate
        if abs(circle.angle_total) >= item.param1 * 2.0 * math.pi:
            self._nav_complete(fw)

    def _radius(self, fw: ModeVehicle, item: MissionItem) -> float:
        return item.param2 if item.command == c.MAV_CMD_NAV_WAYPOINT and item.param2 > 0 \
            else fw.params.scaled("WPNAV_RADIUS")

    def _nav_complete(self, fw: ModeVehicle) -> None:
        seq = fw.missions.current
        fw.mission_item_reached(seq)
        fw.statustext(SEV_INFO, f"Reached command #{seq}")
        self.pending = []
        self._begin_nav_from(fw, seq + 1)

    def pause(self, fw: ModeVehicle) -> bool:
        """ModeAuto::pause: only between waypoints (not already paused, the destination not reached)."""
        if self.stage is not AutoStage.FLY or self.path is None or self.path.paused or self.path.done:
            return False
        self.path.paused = True
        return True

    def resume(self, fw: ModeVehicle) -> bool:
        if self.stage is not AutoStage.FLY or self.path is None or not self.path.paused:
            return False
        self.path.paused = False
        return True

    def _finish(self, fw: ModeVehicle) -> None:
        self.complete = True
        self.nav = None
        self.stage = AutoStage.DONE        # (ArduCopter sends no text for it)
        if fw.land_complete and fw.armed:
            fw.disarm("Mission complete")
        else:
            self.target = (fw.est.x, fw.est.y, fw.est.z) if self.path is None else self.path.end
            self.path = None

    # --- the 100 Hz loop -----------------------------------------------------------------
    def wake(self, fw: ModeVehicle) -> ModeWake:
        """With the mission as run() last saw it: disarmed on the ground (run() returns at once: its mission
        not started, or done; a takeoff's stage excepted): nothing; in RTL's stage, as RTL; holding at a
        waypoint reached: nothing but the heading until its time is up; flying a leg -- to a waypoint, a
        takeoff's altitude, a loiter circle's edge, a landing point -- or landing, with no command or
        condition waiting and no hold begun: the flight core flies the leg until its end (the descent until
        touchdown), and the heading."""
        if fw.missions.version != self._version:
            return RUN_NOW
        if not fw.armed and fw.land_complete and self.stage is not AutoStage.TAKEOFF:
            return IDLE
        if not self._flying_its_item(fw):
            return RUN_NOW
        stage = self.stage
        if stage is AutoStage.RTL:
            if self.rtl is None:
                return RUN_NOW
            wake = self.rtl.wake(fw)                     # (run() runs the RTL's)
            return RUN_NOW if wake.path is not None and self.hold_until_us else wake
        if self.hold_until_us:
            if stage is AutoStage.FLY and 0 < fw.time_us < self.hold_until_us and path_at_end(fw, self.path):
                return ModeWake(self.hold_until_us, yaw=self.yaw_program(fw))
            return RUN_NOW
        if stage is AutoStage.LAND:
            return fly_in_core(descent_in_core(fw, self.land_xy), self.yaw_program(fw))
        if stage in (AutoStage.FLY, AutoStage.TAKEOFF, AutoStage.TO_CIRCLE, AutoStage.TO_LAND):
            return fly_in_core(path_in_core(fw, self.path), self.yaw_program(fw))
        return RUN_NOW

    def _flying_its_item(self, fw: ModeVehicle) -> bool:
        """run() gets past its checks to the active nav command: started, flying, no DO command or
        condition waiting (the caller checks that the mission is as run() last saw it)."""
        return self.started and not fw.land_complete and not self.pending and self.condition is None

    def run(self, fw: ModeVehicle, dt: float) -> None:
        t = fw.targets
        if fw.missions.version != self._version:
            self._version = fw.missions.version
            if self.started and not fw.missions.flight_items():
                self._finish(fw)
        if not self.started:
            if fw.armed and (fw.flying or int(fw.params["AUTO_OPTIONS"]) & AUTO_OPTION_TAKEOFF_WITHOUT_THROTTLE
                             or fw.rc.throttle_raised(fw.params)):
                self.start(fw)
            else:
                return
        if self.stage is AutoStage.DONE:
            if not fw.land_complete:
                t.hold(self.target, t.yaw)
            return
        if fw.land_complete and self.stage not in (AutoStage.TAKEOFF,):
            if self.stage in (AutoStage.LAND, AutoStage.RTL) and fw.armed:
                fw.disarm("Landed")
                self._nav_complete(fw)
            return
        self._run_commands(fw)
        item = self.nav
        if self.stage is AutoStage.RTL:
            assert self.rtl is not None, "AUTO's RTL stage without its RTL"
            self.rtl.run(fw, dt)
            return
        assert item is not None, "AUTO flying without a navigation command"
        if self.stage is AutoStage.LAND:
            descend(fw, self.land_xy, dt)
            self._run_yaw(fw, dt)
            return
        if self.stage is AutoStage.CIRCLE:
            self._run_circle(fw, item, dt)
            return
        pos, vel = self.line.advance(dt)
        t.xy, t.z = XY.POS, Z.POS
        t.pos_ned, t.vel_ned, t.accel_ne = pos, vel, self.line.accel[:2]
        self._run_yaw(fw, dt)
        e = fw.est
        dist = math.sqrt((e.x - self.target[0]) ** 2 + (e.y - self.target[1]) ** 2 + (e.z - self.target[2]) ** 2)
        if self.stage is AutoStage.TAKEOFF:
            if self.line.done and abs(e.z - self.target[2]) < 0.2:
                self._nav_complete(fw)
        elif self.stage is AutoStage.TO_CIRCLE:
            if self.line.done and dist < 0.5:
                self.stage = AutoStage.CIRCLE
                xy, _, _, accel, _ = fw.nav_speeds()
                direction = -1.0 if item.param3 < 0 else 1.0          # a negative radius: counter-clockwise
                self.circle = CirclePath(self.circle_center[:2], self.circle_radius,
                                         direction * abs(math.radians(fw.params["CIRCLE_RATE"])), xy, accel,
                                         start_angle=self.circle_angle)
        elif self.stage is AutoStage.TO_LAND:
            if self.line.done and dist < 0.5:
                self.stage = AutoStage.LAND
                self.land_xy = (self.target[0], self.target[1])
        elif self.stage is AutoStage.FLY:
            cmd = item.command
            radius = self._radius(fw, item)
            if cmd == c.MAV_CMD_NAV_LOITER_UNLIM:
                return
            hold_s = item.param1 if cmd in (c.MAV_CMD_NAV_WAYPOINT, c.MAV_CMD_NAV_SPLINE_WAYPOINT,
                                             c.MAV_CMD_NAV_LOITER_TIME) else 0.0
            if self.hold_until_us:
                if fw.time_us >= self.hold_until_us:
                    self._nav_complete(fw)
                return
            if hold_s <= 0.0 and cmd != c.MAV_CMD_NAV_LOITER_TIME:
                # as AC_WPNav: reached once the target has run its path to the waypoint -- at the corner
                # speed when flown through, else stopped there with the vehicle within the radius
                if self.line.done and (self.line.end_speed > 0.0 or dist <= radius):
                    self._nav_complete(fw)
            elif self.line.done and dist <= min(radius, 1.0):
                self.hold_until_us = fw.time_us + int(hold_s * 1e6)
                if hold_s <= 0.0:
                    self._nav_complete(fw)

    _version = -1

    def landed_state(self, fw: ModeVehicle) -> int:
        if fw.armed and not fw.land_complete:
            if self.stage is AutoStage.TAKEOFF:
                return LANDED_TAKEOFF
            if self.stage is AutoStage.LAND or (self.stage is AutoStage.RTL and self.rtl and self.rtl.stage is ReturnStage.LAND):
                return LANDED_LANDING
        return super().landed_state(fw)

    def mission_state(self) -> int:
        if self.complete:
            return int(c.MISSION_STATE_COMPLETE)
        return int(c.MISSION_STATE_ACTIVE if self.started else c.MISSION_STATE_NOT_STARTED)
