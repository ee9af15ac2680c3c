"""RTL (6, mode_rtl.cpp): climb to RTL_ALT, return home, loiter, then land or hold at RTL_ALT_FINAL; and the
return-and-land stages it shares with SMART_RTL.
"""

from __future__ import annotations

from enum import Enum

from autopilot import core
from autopilot.control import XY, Z
from autopilot.modes.base import (
    IDLE,
    LANDED_LANDING,
    RUN_NOW,
    Mode,
    ModeVehicle,
    ModeWake,
    YawProgram,
    descend,
    descent_in_core,
    face,
    fly_in_core,
    path_in_core,
)
from autopilot.modes.numbers import ModeNumber
from autopilot.navigation import NavSpeeds, StraightLinePath


class ReturnStage(Enum):
    """Where RTL (ModeRTL::SubMode) or SMART_RTL (ModeSmartRTL::SubMode) is on its way back."""
    IDLE = "idle"            # not entered yet
    CLIMB = "climb"          # RTL: INITIAL_CLIMB to RTL_ALT
    RETURN = "return"        # RTL: RETURN_HOME
    LOITER = "loiter"        # RTL: LOITER_AT_HOME for RTL_LOIT_TIME
    FINAL = "final"          # RTL: FINAL_DESCENT to RTL_ALT_FINAL; SMART_RTL: PRELAND_POSITION
    LAND = "land"            # LAND: descending to touchdown
    HOLD = "hold"            # holding at RTL_ALT_FINAL (above 0)
    CLEANUP = "cleanup"      # SMART_RTL: WAIT_FOR_PATH_CLEANUP
    PATH = "path"            # SMART_RTL: PATH_FOLLOWING


class Returning(Mode):
    """What RTL and SMART_RTL share at the end of the way back: land over ``self.dest`` (:attr:`ReturnStage.LAND`) or
    hold the end of the last path, and report LANDING while landing."""

    idle_when_landed = True

    stage = ReturnStage.IDLE
    dest = (0.0, 0.0)
    path: StraightLinePath | None = None
    yaw = 0.0

    path_stages: tuple[ReturnStage, ...] = ()    # the stages in which run() flies ``self.path`` facing ``self.yaw``

    def wake(self, fw: ModeVehicle) -> ModeWake:
        """Landed and disarmed, or holding the end of the way back (RTL_ALT_FINAL) where it holds already:
        nothing; a leg of the way back (facing ``self.yaw``, as ArduCopter's RTL) or the landing descent: the
        flight core flies it."""
        if self.landed_idle(fw) or self._holding(fw):
            return IDLE
        if self.stage is ReturnStage.LAND:
            return fly_in_core(descent_in_core(fw, self.dest))
        if self.stage not in self.path_stages:
            return RUN_NOW
        return fly_in_core(path_in_core(fw, self.path), YawProgram(core.YAW_FIXED, self.yaw))

    def _holding(self, fw: ModeVehicle) -> bool:
        return (self.stage is ReturnStage.HOLD and not fw.land_complete and self.path is not None
                and fw.targets.holds(self.path.end, self.yaw))

    def _land_or_hold(self, fw: ModeVehicle, dt: float) -> None:
        if self.stage is ReturnStage.LAND:
            descend(fw, self.dest, dt)
        else:
            fw.targets.hold(self.line.end, self.yaw)

    def landed_state(self, fw: ModeVehicle) -> int:
        if fw.armed and not fw.land_complete and self.stage is ReturnStage.LAND:
            return LANDED_LANDING
        return super().landed_state(fw)


class RTL(Returning):
    """RTL (6): climb to RTL_ALT, return home at WPNAV_SPEED (RTL_SPEED), loiter, descend, land, disarm."""

    number = ModeNumber.RTL
    is_autopilot = True
    path_stages = (ReturnStage.CLIMB, ReturnStage.RETURN, ReturnStage.FINAL)

    def enter(self, fw: ModeVehicle) -> str | None:
        fw.reset_nav_speeds()
        p = fw.params
        alt_now = fw.home_ned[2] - fw.est.z
        # home, or the nearest rally point (at its altitude if that is higher), as ArduCopter's return target
        self.dest, rally_alt, _where = fw.rtl_destination()
        self.return_alt = max(alt_now, p.scaled("RTL_ALT"), rally_alt)
        self.final_alt = p.scaled("RTL_ALT_FINAL")
        self.stage = ReturnStage.CLIMB
        self.yaw = fw.est.yaw
        start = (fw.est.x, fw.est.y, fw.est.z)
        self.path = StraightLinePath(start, (start[0], start[1], fw.home_ned[2] - self.return_alt),
                                     *fw.nav_speeds())
        self.loiter_until_us = 0          # (ArduCopter's RTL says nothing of where it returns: none here either)
        return None

    def wake(self, fw: ModeVehicle) -> ModeWake:
        """As :class:`Returning`; loitering over home where it loiters already: nothing until RTL_LOIT_TIME
        is up."""
        if (self.stage is ReturnStage.LOITER and not fw.land_complete and fw.time_us < self.loiter_until_us
                and fw.targets.holds(self.line.end, self.yaw)):
            return ModeWake(self.loiter_until_us)
        return super().wake(fw)

    def _speeds(self, fw: ModeVehicle) -> NavSpeeds:
        xy, up, dn, acc_xy, acc_z = fw.nav_speeds()
        rtl = fw.params.scaled("RTL_SPEED")
        return (rtl or xy), up, dn, acc_xy, acc_z

    def run(self, fw: ModeVehicle, dt: float) -> None:
        t = fw.targets
        if fw.land_complete:
            if fw.armed and self.stage is ReturnStage.LAND:
                fw.disarm("Landed")
            return
        home = fw.home_ned
        dest = self.dest
        if self.stage in (ReturnStage.CLIMB, ReturnStage.RETURN, ReturnStage.FINAL):
            pos, vel = self.line.advance(dt)
            t.xy, t.z = XY.POS, Z.POS
            t.pos_ned, t.vel_ned, t.accel_ne = pos, vel, self.line.accel[:2]
            t.yaw = self.yaw
            t.yaw_rate = 0.0
            if self.line.done:
                if self.stage is ReturnStage.CLIMB:
                    self.stage = ReturnStage.RETURN
                    here = self.line.end
                    goal = (dest[0], dest[1], here[2])
                    self.path = StraightLinePath(here, goal, *self._speeds(fw))
                    if fw.params["WP_YAW_BEHAVIOR"] == 1:
                        self.yaw = face(fw, here, goal, self.yaw)
                elif self.stage is ReturnStage.RETURN:
                    self.stage = ReturnStage.LOITER
                    self.loiter_until_us = fw.time_us + int(fw.params["RTL_LOIT_TIME"]) * 1000
                elif self.stage is ReturnStage.FINAL:
                    self.stage = ReturnStage.HOLD
        elif self.stage is ReturnStage.LOITER:
            t.hold(self.line.end, self.yaw)
            if fw.time_us >= self.loiter_until_us:
                if self.final_alt > 0.0:
                    self.stage = ReturnStage.FINAL
                    here = self.line.end
                    self.path = StraightLinePath(here, (dest[0], dest[1], home[2] - self.final_alt),
                                                 *fw.nav_speeds())
                else:
                    self.stage = ReturnStage.LAND
        else:
            self._land_or_hold(fw, dt)
