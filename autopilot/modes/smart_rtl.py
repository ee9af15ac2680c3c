"""SMART_RTL (21, mode_smart_rtl.cpp): return along the breadcrumbs recorded in flight, then land.
"""

from __future__ import annotations

import math

from autopilot.control import XY, Z
from autopilot.modes.base import ModeVehicle, Stopper, face
from autopilot.modes.numbers import ModeNumber
from autopilot.modes.rtl import Returning, ReturnStage
from autopilot.navigation import NavSpeeds, StraightLinePath
from autopilot.smartrtl import CLEANUP_SLICES_WAITING


class SmartRTL(Returning):
    """SMART_RTL (21): retrace the recorded path to the arming point, then land (or hold RTL_ALT_FINAL)."""

    number = ModeNumber.SMART_RTL
    is_autopilot = True
    path_stages = (ReturnStage.PATH, ReturnStage.FINAL)

    def enter(self, fw: ModeVehicle) -> str | None:
        if fw.land_complete or not fw.armed:
            return "SmartRTL: not flying"
        here = (fw.est.x, fw.est.y, fw.est.z)
        if not fw.breadcrumbs.request_route(here, fw.params["SRTL_ACCURACY"]):
            why = fw.breadcrumbs.failed or "no path recorded"
            return f"SmartRTL unavailable: {why}"
        fw.reset_nav_speeds()
        self.stage = ReturnStage.CLEANUP               # ModeSmartRTL's WAIT_FOR_PATH_CLEANUP: brake and wait for the path
        self.stopper = Stopper(fw, fw.params.scaled("BRAKE_DECEL"))
        self.yaw = fw.est.yaw
        self.path = None
        return None

    def exit(self, fw: ModeVehicle) -> None:
        fw.breadcrumbs.cancel_route()

    def _start_route(self, fw: ModeVehicle) -> None:
        ready = fw.breadcrumbs.route_ready
        assert ready is not None, "the route is taken once it is ready"
        self.route = fw.breadcrumbs.to_route(ready)
        fw.breadcrumbs.route_ready = None
        self.index = -1
        self.stage = ReturnStage.PATH
        self._next_leg(fw, (fw.est.x, fw.est.y, fw.est.z))

    def _next_leg(self, fw: ModeVehicle, start: tuple[float, float, float]) -> None:
        self.index += 1
        goal = self.route[self.index]
        after = self.route[self.index + 1] if self.index + 1 < len(self.route) else None
        xy = fw.nav_speeds()[0]
        end_speed = 0.0
        if after is not None:                    # through the corner at the speed its turn allows
            a = [g - s for s, g in zip(start, goal)]
            b = [n - g for g, n in zip(goal, after)]
            na, nb = math.hypot(*a), math.hypot(*b)
            if na > 1e-6 and nb > 1e-6:
                end_speed = xy * max(0.0, sum(x * y for x, y in zip(a, b)) / (na * nb)) ** 2
        initial = self.path.end_speed if self.path is not None else 0.0
        speeds: NavSpeeds = fw.nav_speeds()
        self.path = StraightLinePath(start, goal, *speeds, initial_speed=initial, end_speed=end_speed)
        self.yaw = face(fw, start, goal, self.yaw)

    def run(self, fw: ModeVehicle, dt: float) -> None:
        t = fw.targets
        if fw.land_complete:
            if fw.armed:
                fw.disarm("Landed")
            return
        if self.stage is ReturnStage.CLEANUP:
            self.stopper.run(fw, dt)
            fw.breadcrumbs.work(CLEANUP_SLICES_WAITING)
            if fw.breadcrumbs.route_ready is None:
                return
            self._start_route(fw)
        if self.stage in (ReturnStage.PATH, ReturnStage.FINAL):
            pos, vel = self.line.advance(dt)
            t.xy, t.z = XY.POS, Z.POS
            t.pos_ned, t.vel_ned, t.accel_ne = pos, vel, self.line.accel[:2]
            t.yaw, t.yaw_rate = self.yaw, 0.0
            if not self.line.done:
                return
            if self.stage is ReturnStage.PATH and self.index + 1 < len(self.route):
                self._next_leg(fw, self.line.end)
            elif self.stage is ReturnStage.PATH:
                end = self.line.end
                final = fw.params.scaled("RTL_ALT_FINAL")
                self.dest = end[:2]
                if final > 0.0:                  # as RTL: hold RTL_ALT_FINAL above the start instead of landing
                    self.stage = ReturnStage.FINAL
                    self.path = StraightLinePath(end, (end[0], end[1], fw.home_ned[2] - final), *fw.nav_speeds())
                else:
                    self.stage = ReturnStage.LAND
            else:
                self.stage = ReturnStage.HOLD
        else:
            self._land_or_hold(fw, dt)
