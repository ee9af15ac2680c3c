"""ZIGZAG (24): fly back and forth between two stored points (ArduCopter's mode_zigzag.cpp), for spraying.

Flown as LOITER until points A and B are stored with an RCn_OPTION 61 switch (ZigZag SaveWP: low stores A,
high B, at the position target; "ZIGZAG: point A stored").  With both stored, the same switch low or high
flies to the closest point of the line through A (or B) perpendicular to AB, at the current altitude,
along a WPNAV path ("ZIGZAG: moving to A"), with the pilot steering the heading; arrived within 3 m (and
ZIGZ_WP_DELAY), control returns to the pilot, holding there ("ZIGZAG: manual control"); the middle
position returns it at once.  With ZIGZ_AUTO_ENABLE, an RCn_OPTION 83 switch high (ZigZag Auto) runs the
pattern itself: ZIGZ_SIDE_DIST sideways in ZIGZ_DIRECTION (relative to the heading), across to the other
line, sideways again, for ZIGZ_LINE_NUM lines (-1: until stopped; low or middle suspends, high resumes).
No sprayer is emulated (ZIGZ_SPRAYER).
"""

from __future__ import annotations

import math
from enum import Enum

from autopilot.control import XY, Z
from autopilot.logger import EV_ZIGZAG_STORE_A, EV_ZIGZAG_STORE_B
from autopilot.modes.base import ModeVehicle
from autopilot.modes.loiter import Loiter
from autopilot.modes.numbers import ModeNumber
from autopilot.modes.stick import pilot_yaw
from autopilot.navigation import StraightLinePath
from autopilot.severity import SEV_INFO

WP_RADIUS_M = 3.0                       # ZIGZAG_WP_RADIUS_CM


LINE_INFINITY = -1
class ZigZagStage(Enum):
    """ModeZigZag's zigzag_state."""
    STORING_POINTS = "storing"       # storing points A and B (the pilot flies as in LOITER)
    AUTO = "auto"                    # flying to a destination
    MANUAL_REGAIN = "manual_regain"  # the pilot has it again after AUTO


class ZigZagAuto(Enum):
    """ModeZigZag's auto_state: what AUTO is doing."""
    AB_MOVING = "ab_moving"          # between A and B
    SIDEWAYS = "sideways"            # a side step
    MANUAL = "manual"                # none (the pilot flies)


STORING_POINTS, AUTO, MANUAL_REGAIN = tuple(ZigZagStage)
AB_MOVING, SIDEWAYS, MANUAL = tuple(ZigZagAuto)
FORWARD, RIGHT, BACKWARD, LEFT = 0, 1, 2, 3


DIRECTIONS = ("forward", "right", "backward", "left")


def _direction(fw: ModeVehicle) -> int:
    """ZIGZ_DIRECTION as ModeZigZag constrains it (0 forward .. 3 left)."""
    return max(0, min(3, int(fw.params["ZIGZ_DIRECTION"])))


def _closest_point(p: tuple[float, float], a: tuple[float, float], b: tuple[float, float]) -> tuple[float, float]:
    """The point of segment a-b closest to p (Vector2f::closest_point)."""
    dx, dy = b[0] - a[0], b[1] - a[1]
    n = dx * dx + dy * dy
    if n == 0.0:
        return a
    t = max(0.0, min(1.0, ((p[0] - a[0]) * dx + (p[1] - a[1]) * dy) / n))
    return a[0] + t * dx, a[1] + t * dy


class ZigZag(Loiter):
    number = ModeNumber.ZIGZAG
    idle_when_landed = False      # its AUTO stage hands back to the pilot when landed

    def enter(self, fw: ModeVehicle) -> str | None:
        super().enter(fw)
        self.stage = STORING_POINTS
        self.dest_a: tuple[float, float] | None = None     # the points A and B stored (local NE [m])
        self.dest_b: tuple[float, float] | None = None
        self.path: StraightLinePath | None = None
        self.dest: tuple[float, float, float] | None = None
        self.side_dest: tuple[float, float, float] | None = None
        self._init_auto()
        return None

    def _init_auto(self) -> None:
        self.is_auto = False
        self.auto_stage = MANUAL
        self.line_count = 0
        self.suspended = False
        self.ab_dest = "A"
        self.reached_us = 0

    def wp_ned(self, fw: ModeVehicle) -> tuple[float, float, float] | None:
        return self.dest if self.stage == AUTO else None

    # --- the switches ----------------------------------------------------------------
    def _here(self, fw: ModeVehicle) -> tuple[float, float]:
        return fw.targets.pos_ned[0], fw.targets.pos_ned[1]          # pos_control's desired position

    def save_or_move_to(self, fw: ModeVehicle, which: str) -> None:
        """ModeZigZag::save_or_move_to_destination."""
        if self.stage == STORING_POINTS:
            here = self._here(fw)
            if which == "A":
                self.dest_a = here
            else:
                self.dest_b = here
            fw.statustext(SEV_INFO, f"{self.name}: point {which} stored")
            fw.logger.event(fw, EV_ZIGZAG_STORE_A if which == "A" else EV_ZIGZAG_STORE_B)
            if self.dest_a is not None and self.dest_b is not None and self.dest_a != self.dest_b:
                self.stage = MANUAL_REGAIN
            return
        dest = self._next_dest(fw, which)
        if dest is None:
            return
        self._fly_to(fw, dest)
        self.auto_stage = AB_MOVING
        self.ab_dest = which
        if not self.is_auto or int(fw.params["ZIGZ_LINE_NUM"]) == LINE_INFINITY:
            fw.statustext(SEV_INFO, f"{self.name}: moving to {which}")
        else:
            self.line_count += 1
            fw.statustext(SEV_INFO, f"{self.name}: moving to {which} (line {self.line_count}/{int(fw.params['ZIGZ_LINE_NUM'])})")

    def _fly_to(self, fw: ModeVehicle, dest: tuple[float, float, float]) -> None:
        start = fw.targets.pos_ned
        self.dest = dest
        self.path = StraightLinePath(start, dest, *fw.nav_speeds())
        self.stage = AUTO
        self.reached_us = 0

    def _next_dest(self, fw: ModeVehicle, which: str) -> tuple[float, float, float] | None:
        """calculate_next_dest: the closest point of the line through A (or B) perpendicular to AB."""
        a, b = self.dest_a, self.dest_b
        if a is None or b is None:
            return None
        abx, aby = b[0] - a[0], b[1] - a[1]
        if abx == 0.0 and aby == 0.0:
            return None
        start = a if which == "A" else b
        here = self._here(fw)
        to_start = math.hypot(here[0] - start[0], here[1] - start[1])
        ab = math.hypot(abx, aby)
        k = to_start / ab if to_start > ab else 1.0
        p1 = (start[0] - aby * k, start[1] + abx * k)
        p2 = (start[0] + aby * k, start[1] - abx * k)
        n, e = _closest_point(here, p1, p2)
        alt = self.dest[2] if self.stage == AUTO and self.dest is not None else fw.targets.pos_ned[2]
        return n, e, alt

    def _side_dest(self, fw: ModeVehicle) -> tuple[float, float, float] | None:
        """calculate_side_dest: ZIGZ_SIDE_DIST across AB, on the side ZIGZ_DIRECTION gives from the heading."""
        a, b = self.dest_a, self.dest_b
        assert a is not None and b is not None, "a side step needs A and B"
        abx, aby = b[0] - a[0], b[1] - a[1]
        direction = _direction(fw)
        cy, sy = fw.est.cos_yaw, fw.est.sin_yaw
        if direction in (RIGHT, LEFT):
            sign = -sy * aby + cy * -abx
            positive = sign * (1 if direction == RIGHT else -1) > 0.0
        else:
            sign = cy * aby + sy * -abx
            positive = sign * (1 if direction == FORWARD else -1) > 0.0
        side = (aby, -abx) if positive else (-aby, abx)
        length = math.hypot(*side)
        if length == 0.0:
            return None
        k = max(0.1, min(100.0, fw.params["ZIGZ_SIDE_DIST"])) / length
        here = self._here(fw)
        return here[0] + side[0] * k, here[1] + side[1] * k, fw.targets.pos_ned[2]

    def move_to_side(self, fw: ModeVehicle) -> None:
        if self.dest_a is None or self.dest_b is None or self.dest_a == self.dest_b:
            return
        dest = self._side_dest(fw)
        if dest is None:
            return
        self.auto_stage = SIDEWAYS
        self.side_dest = dest
        self._fly_sideways(fw)

    def _fly_sideways(self, fw: ModeVehicle) -> None:
        assert self.side_dest is not None, "sideways to nowhere"
        self._fly_to(fw, self.side_dest)
        fw.statustext(SEV_INFO, f"{self.name}: moving to {DIRECTIONS[_direction(fw)]}")

    def return_to_manual_control(self, fw: ModeVehicle, maintain_target: bool) -> None:
        if self.stage != AUTO:
            return
        self.stage = MANUAL_REGAIN
        self.vel = [0.0, 0.0]
        if maintain_target and self.dest is not None:
            self.hold_xy = self.dest[:2]            # loiter_nav->init_target at the destination
            self.hold = self.dest[2]
        else:
            self.hold_xy = (fw.est.x, fw.est.y)
            self.hold = None
        self.path = None
        self.is_auto = False
        fw.statustext(SEV_INFO, f"{self.name}: manual control")

    def run_auto(self, fw: ModeVehicle) -> None:
        if not fw.params["ZIGZ_AUTO_ENABLE"] or self.stage != MANUAL_REGAIN:
            return
        self.is_auto = True
        if self.suspended and self.line_count <= int(fw.params["ZIGZ_LINE_NUM"]):
            if self.auto_stage == AB_MOVING:
                self.line_count -= 1
                self.save_or_move_to(fw, self.ab_dest)
            elif self.auto_stage == SIDEWAYS:
                self._fly_sideways(fw)
        else:
            self.move_to_side(fw)

    def suspend_auto(self, fw: ModeVehicle) -> None:
        if not fw.params["ZIGZ_AUTO_ENABLE"]:
            return
        if self.auto_stage != MANUAL:
            self.suspended = True
            self.return_to_manual_control(fw, True)

    # --- the 100 Hz loop ---------------------------------------------------------------
    def _reached(self, fw: ModeVehicle) -> bool:
        if not self.line.done:
            return False
        e = fw.est
        if self.dest is None or math.dist((e.x, e.y, e.z), self.dest) > WP_RADIUS_M:
            return False
        if not self.reached_us:
            self.reached_us = fw.time_us
        delay_s = max(0, min(127, int(fw.params["ZIGZ_WP_DELAY"])))
        return fw.time_us - self.reached_us >= delay_s * 1_000_000

    def run(self, fw: ModeVehicle, dt: float) -> None:
        line_num = max(LINE_INFINITY, min(32767, int(fw.params["ZIGZ_LINE_NUM"])))
        if self.stage == AUTO:
            if not fw.armed or fw.land_complete:
                self.return_to_manual_control(fw, False)
            elif self._reached(fw):
                if self.is_auto:
                    if line_num == LINE_INFINITY or self.line_count < line_num:
                        if self.auto_stage == SIDEWAYS:
                            self.save_or_move_to(fw, "B" if self.ab_dest == "A" else "A")
                        else:
                            self.move_to_side(fw)
                    else:
                        self._init_auto()
                        self.return_to_manual_control(fw, True)
                else:
                    self.return_to_manual_control(fw, True)
            else:
                t = fw.targets
                pos, vel = self.line.advance(dt)
                t.xy, t.z = XY.POS, Z.POS
                t.pos_ned, t.vel_ned, t.accel_ne = pos, vel, self.line.accel[:2]
                pilot_yaw(fw, dt)
        if self.stage in (STORING_POINTS, MANUAL_REGAIN):
            super().run(fw, dt)
