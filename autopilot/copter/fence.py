"""fence.cpp: the fence's zones from the stored FENCE plan, its breaches checked at 25 Hz and acted on
(FENCE_ACTION), and a GUIDED destination refused outside it."""

from __future__ import annotations

from autopilot.copter.events import set_mode_or_land
from autopilot.copter.vehicle import Copter
from autopilot.fence import ALT_MAX, GIVE_UP_DISTANCE, Fence, kind_names
from autopilot.mission import FENCE
from autopilot.modes.numbers import ModeNumber, ModeReason
from autopilot.severity import SEV_CRITICAL, SEV_WARNING

RTL, LAND, BRAKE, SMART_RTL = ModeNumber.RTL, ModeNumber.LAND, ModeNumber.BRAKE, ModeNumber.SMART_RTL
FENCE_ACTION_MODES = {1: (RTL,), 2: (LAND,), 3: (SMART_RTL, RTL), 4: (BRAKE,), 5: (SMART_RTL,)}


class FenceCheck:
    def __init__(self, fw: Copter, fence: Fence) -> None:
        self.fw = fw
        self.fence = fence
        self.plan_version = -1      # the mission store's version the fence zones were loaded from

    @property
    def synced(self) -> bool:
        """The zones are the stored FENCE plan's."""
        return self.plan_version == self.fw.missions.version

    def zones(self) -> Fence:
        """The fence, with the zones of the stored FENCE plan (reloaded when the plan has changed)."""
        fw = self.fw
        if not self.synced:
            self.plan_version = fw.missions.version
            why = self.fence.load(fw.missions.items[FENCE], fw.origin)
            if why:
                fw.statustext(SEV_WARNING, why)
        return self.fence

    def update(self) -> None:
        """ArduCopter's fence_check: breaches are tracked armed or not (pre-arm needs them); acted on armed."""
        fence = self.zones()
        fw = self.fw
        if not fence.enabled or not fw.est.valid:
            return
        hn, he, hd = fw.home_ned
        est = fw.est
        new = fence.check(est.x - hn, est.y - he, hd - est.z, est.x, est.y, fw.time_us)
        if not new or not fw.armed:
            return
        if not fw.land_complete:
            fw.statustext(SEV_CRITICAL, f"Fence breached: {kind_names(new)}")
        if fence.action == 0:
            return
        manual_idle = (fw.mode.number == ModeNumber.STABILIZE and not fw.rc.throttle_raised(fw.params)
                       and not fw.radio_failsafe and not fence.breaches & ALT_MAX)
        if fw.land_complete or manual_idle:
            fw.disarm("fence breach")
        elif fence.breach_distance(new) > GIVE_UP_DISTANCE:
            set_mode_or_land(fw, LAND, reason=ModeReason.FENCE_BREACHED)
        else:
            set_mode_or_land(fw, *FENCE_ACTION_MODES.get(fence.action, (RTL,)), reason=ModeReason.FENCE_BREACHED)

    def refuses(self, pos_ned: tuple[float, float, float]) -> str | None:
        """Why a GUIDED destination (local NED from the origin) is refused: outside an active fence."""
        hn, he, hd = self.fw.home_ned
        n, e, d = pos_ned
        if self.fence.destination_allowed(n - hn, e - he, hd - d, n, e):
            return None
        return "Guided target outside the fence"
