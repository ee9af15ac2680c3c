"""Mission storage and validation (ArduPilot's AP_Mission, for the three mission types).

Items are kept in MISSION_ITEM_INT form: ``x``/``y`` are latitude/longitude
in 1e-7 degrees for global frames, metres * 1e4 for MAV_FRAME_LOCAL_NED
(north/east of home, as ArduPilot accepts it), and unused for MAV_FRAME_MISSION.
Item 0 of the flight plan is home, as in ArduPilot: on upload it is accepted
and ignored, on download it is the current home.  One departure: an item 0
that cannot be a home position -- a waypoint above the ground in a relative
frame -- is what MAVSDK's Mission plugin sends as its first waypoint (MAVSDK
GitHub issue 2023); it is kept and flown first rather than silently dropped.  Everything that cannot be flown is
refused at upload with the MAV_MISSION_RESULT that says why.
"""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass
from typing import Any

from pymavlink.dialects.v20 import ardupilotmega as mavlink

from autopilot.geo import Location, global_to_ned
from autopilot.hal import MissionStorage
from autopilot.persistence import reject_stored

MISSION, FENCE, RALLY = mavlink.MAV_MISSION_TYPE_MISSION, mavlink.MAV_MISSION_TYPE_FENCE, mavlink.MAV_MISSION_TYPE_RALLY
MISSION_TYPES = (MISSION, FENCE, RALLY)
MAX_ITEMS = 700            # ArduPilot SITL's flight-plan capacity

NAV_COMMANDS = {
    mavlink.MAV_CMD_NAV_WAYPOINT, mavlink.MAV_CMD_NAV_LOITER_UNLIM, mavlink.MAV_CMD_NAV_LOITER_TIME,
    mavlink.MAV_CMD_NAV_RETURN_TO_LAUNCH, mavlink.MAV_CMD_NAV_LAND, mavlink.MAV_CMD_NAV_TAKEOFF,
    mavlink.MAV_CMD_NAV_SPLINE_WAYPOINT, mavlink.MAV_CMD_NAV_LOITER_TURNS,
}
DO_COMMANDS = {mavlink.MAV_CMD_DO_CHANGE_SPEED, mavlink.MAV_CMD_DO_JUMP, mavlink.MAV_CMD_DO_SET_HOME,
               mavlink.MAV_CMD_DO_SET_SERVO, mavlink.MAV_CMD_DO_SET_RELAY, mavlink.MAV_CMD_DO_SET_ROI,
               mavlink.MAV_CMD_DO_SET_ROI_LOCATION, mavlink.MAV_CMD_DO_SET_ROI_NONE,
               mavlink.MAV_CMD_DO_REPEAT_SERVO, mavlink.MAV_CMD_DO_REPEAT_RELAY, mavlink.MAV_CMD_DO_LAND_START,
               mavlink.MAV_CMD_DO_RETURN_PATH_START, mavlink.MAV_CMD_DO_MOUNT_CONTROL, mavlink.MAV_CMD_DO_WINCH,
               mavlink.MAV_CMD_DO_GUIDED_LIMITS}
#: DO items ModeAuto::start_command takes and that change nothing on this vehicle, as on ArduCopter SITL's default
#: set-up: DO_MOUNT_CONTROL with no mount (MNT1_TYPE 0), DO_WINCH with no winch (WINCH_TYPE 0), DO_GUIDED_LIMITS
#: (the limits of a NAV_GUIDED_ENABLE, which no item here flies), DO_RETURN_PATH_START (a marker, as DO_LAND_START)
INERT_DO_COMMANDS = {mavlink.MAV_CMD_DO_RETURN_PATH_START, mavlink.MAV_CMD_DO_MOUNT_CONTROL, mavlink.MAV_CMD_DO_WINCH,
                     mavlink.MAV_CMD_DO_GUIDED_LIMITS, mavlink.MAV_CMD_DO_LAND_START}
CONDITION_COMMANDS = {mavlink.MAV_CMD_CONDITION_YAW, mavlink.MAV_CMD_CONDITION_DELAY}
#: AP_Mission::Mission_Command::type(): each command's name in "Mission: N TYPE", sent as it starts
COMMAND_TYPES = {
    mavlink.MAV_CMD_NAV_WAYPOINT: "WP", mavlink.MAV_CMD_NAV_SPLINE_WAYPOINT: "SplineWP",
    mavlink.MAV_CMD_NAV_RETURN_TO_LAUNCH: "RTL", mavlink.MAV_CMD_NAV_LOITER_UNLIM: "LoitUnlim",
    mavlink.MAV_CMD_NAV_LOITER_TIME: "LoitTime", mavlink.MAV_CMD_NAV_LOITER_TURNS: "LoitTurns",
    mavlink.MAV_CMD_NAV_TAKEOFF: "Takeoff", mavlink.MAV_CMD_NAV_LAND: "Land",
    mavlink.MAV_CMD_CONDITION_DELAY: "CondDelay", mavlink.MAV_CMD_CONDITION_YAW: "CondYaw",
    mavlink.MAV_CMD_DO_CHANGE_SPEED: "ChangeSpeed", mavlink.MAV_CMD_DO_SET_HOME: "SetHome",
    mavlink.MAV_CMD_DO_SET_SERVO: "SetServo", mavlink.MAV_CMD_DO_SET_RELAY: "SetRelay",
    mavlink.MAV_CMD_DO_REPEAT_SERVO: "RepeatServo", mavlink.MAV_CMD_DO_REPEAT_RELAY: "RepeatRelay",
    mavlink.MAV_CMD_DO_SET_ROI: "SetROI", mavlink.MAV_CMD_DO_GUIDED_LIMITS: "GuidedLimits",
    mavlink.MAV_CMD_DO_LAND_START: "LandStart", mavlink.MAV_CMD_DO_MOUNT_CONTROL: "MountControl",
    mavlink.MAV_CMD_DO_WINCH: "Winch", mavlink.MAV_CMD_DO_JUMP: "Jump",
    # (AP_Mission stores these two as DO_SET_ROI; the type() read has no DO_RETURN_PATH_START case, which a SITL
    # build would panic on: named here as ArduPilot names its commands)
    mavlink.MAV_CMD_DO_SET_ROI_LOCATION: "SetROI", mavlink.MAV_CMD_DO_SET_ROI_NONE: "SetROI",
    mavlink.MAV_CMD_DO_RETURN_PATH_START: "ReturnPathStart",
}
#: commands that need a position (x, y, z)
POSITIONAL = NAV_COMMANDS - {mavlink.MAV_CMD_NAV_RETURN_TO_LAUNCH}
FENCE_COMMANDS = {
    mavlink.MAV_CMD_NAV_FENCE_RETURN_POINT, mavlink.MAV_CMD_NAV_FENCE_POLYGON_VERTEX_INCLUSION,
    mavlink.MAV_CMD_NAV_FENCE_POLYGON_VERTEX_EXCLUSION, mavlink.MAV_CMD_NAV_FENCE_CIRCLE_INCLUSION,
    mavlink.MAV_CMD_NAV_FENCE_CIRCLE_EXCLUSION,
}
RALLY_COMMANDS = {mavlink.MAV_CMD_NAV_RALLY_POINT}

GLOBAL_FRAMES = {mavlink.MAV_FRAME_GLOBAL, mavlink.MAV_FRAME_GLOBAL_INT}
RELATIVE_FRAMES = {mavlink.MAV_FRAME_GLOBAL_RELATIVE_ALT, mavlink.MAV_FRAME_GLOBAL_RELATIVE_ALT_INT,
                   mavlink.MAV_FRAME_GLOBAL_TERRAIN_ALT, mavlink.MAV_FRAME_GLOBAL_TERRAIN_ALT_INT}
POSITION_FRAMES = GLOBAL_FRAMES | RELATIVE_FRAMES | {mavlink.MAV_FRAME_LOCAL_NED}


@dataclass(frozen=True)
class MissionItem:
    seq: int
    frame: int
    command: int
    current: int
    autocontinue: int
    param1: float
    param2: float
    param3: float
    param4: float
    x: int
    y: int
    z: float
    mission_type: int = MISSION

    def to_dict(self) -> dict[str, Any]:
        return asdict(self)

    @classmethod
    def from_dict(cls, d: dict[str, Any]) -> MissionItem:
        return cls(**{k: d[k] for k in cls.__dataclass_fields__})

    @property
    def is_nav(self) -> bool:
        return self.command in NAV_COMMANDS


def plan_not_saved(error: str) -> str:
    """What the vehicle says of a flight plan the disk refused (it goes back to the stored one)."""
    return f"Flight plan not saved ({error}); the stored plan is unchanged"


def rally_item(seq: int, lat_e7: int, lng_e7: int, alt_m: float, break_alt_m: float = 0.0, land_dir_cd: float = 0.0,
               flags: float = 0.0) -> MissionItem:
    """A rally point as stored: RallyLocation's break altitude, landing direction and flags kept in param1-3
    (a mission download shows them as 0, as ArduPilot's MissionItemProtocol_Rally)."""
    return MissionItem(seq, mavlink.MAV_FRAME_GLOBAL_RELATIVE_ALT, mavlink.MAV_CMD_NAV_RALLY_POINT, 0, 0,
                       break_alt_m, land_dir_cd, flags, 0.0, lat_e7, lng_e7, alt_m, RALLY)


def from_float_item(msg: Any) -> MissionItem:
    """A legacy MISSION_ITEM (float degrees / metres) in MISSION_ITEM_INT form."""
    frame = msg.frame
    if frame == mavlink.MAV_FRAME_LOCAL_NED:
        x, y = _to_int(msg.x * 1e4), _to_int(msg.y * 1e4)
    else:
        x, y = _to_int(msg.x * 1e7), _to_int(msg.y * 1e7)
    return MissionItem(msg.seq, int_frame(frame), msg.command, msg.current, msg.autocontinue, msg.param1,
                       msg.param2, msg.param3, msg.param4, x, y, msg.z, getattr(msg, "mission_type", 0))


def int_frame(frame: int) -> int:
    """The *_INT twin of a float-coordinate global frame (stored form)."""
    return int({mavlink.MAV_FRAME_GLOBAL: mavlink.MAV_FRAME_GLOBAL_INT,
            mavlink.MAV_FRAME_GLOBAL_RELATIVE_ALT: mavlink.MAV_FRAME_GLOBAL_RELATIVE_ALT_INT,
            mavlink.MAV_FRAME_GLOBAL_TERRAIN_ALT: mavlink.MAV_FRAME_GLOBAL_TERRAIN_ALT_INT}.get(frame, frame))


def _to_int(v: float) -> int:
    if not math.isfinite(v) or abs(v) > 2**31 - 1:
        return 2**31 - 1          # flagged invalid by validate()
    return int(round(v))


def from_int_item(msg: Any) -> MissionItem:
    return MissionItem(msg.seq, int_frame(msg.frame), msg.command, msg.current, msg.autocontinue, msg.param1,
                       msg.param2, msg.param3, msg.param4, msg.x, msg.y, msg.z, getattr(msg, "mission_type", 0))


def is_home_slot(item: MissionItem) -> bool:
    """True when item 0 of a flight plan is the home placeholder ArduPilot ignores.

    False only for what MAVSDK's Mission plugin sends there: a NAV_WAYPOINT in a
    relative frame, at a real latitude/longitude and above the ground -- which
    no ground station sends as a home position.
    """
    mavsdk_first_waypoint = (item.command == mavlink.MAV_CMD_NAV_WAYPOINT and item.frame in RELATIVE_FRAMES
                             and (item.x, item.y) != (0, 0) and item.z > 0.5)
    return not mavsdk_first_waypoint


def position_ned(item: MissionItem, origin: Location, home: Location, home_ned: tuple[float, float, float],
                 here_ne: tuple[float, float],
                 here_d: float | None = None) -> tuple[float, float, float]:
    """Local NED [m] from ``origin`` of a positional item (mission, fence or rally) in any position frame:
    LOCAL_NED (metres * 1e4 north and east, z down from home), GLOBAL (AMSL) or relative to home (terrain:
    flat at home).  Latitude and longitude 0 mean ``here_ne``, as in ArduPilot; with ``here_d`` (missions), an
    altitude of 0 means the current altitude (ArduCopter's ModeAuto::loc_from_cmd)."""
    if item.frame == mavlink.MAV_FRAME_LOCAL_NED:
        return item.x * 1e-4, item.y * 1e-4, home_ned[2] + item.z
    alt_amsl = item.z if item.frame in GLOBAL_FRAMES else home.alt_amsl + item.z
    if item.x == 0 and item.y == 0:
        n, e, d = here_ne[0], here_ne[1], global_to_ned(origin, origin.lat_deg, origin.lon_deg, alt_amsl)[2]
    else:
        n, e, d = global_to_ned(origin, item.x * 1e-7, item.y * 1e-7, alt_amsl)
    if item.z == 0 and here_d is not None:
        d = here_d
    return n, e, d


LOCATION_ALT_MAX_M = 83886.07      # ArduPilot's LOCATION_ALT_MAX_M: an altitude in cm must fit 24 bits


def validate(item: MissionItem, count: int) -> int:
    """MAV_MISSION_ACCEPTED, or the MAV_MISSION_RESULT that refuses the item."""
    return int(_validate(item, count))


def _validate(item: MissionItem, count: int) -> Any:
    r = mavlink
    if item.mission_type == MISSION:
        allowed = NAV_COMMANDS | DO_COMMANDS | CONDITION_COMMANDS
    elif item.mission_type == FENCE:
        allowed = FENCE_COMMANDS
    elif item.mission_type == RALLY:
        allowed = RALLY_COMMANDS
    else:
        return r.MAV_MISSION_UNSUPPORTED
    if item.mission_type == MISSION and item.seq == 0 and is_home_slot(item):
        return r.MAV_MISSION_ACCEPTED               # home: accepted and ignored
    if item.command not in allowed:
        return r.MAV_MISSION_UNSUPPORTED
    # AP_Mission::sanity_check_params: NaN only in param4 of WAYPOINT, LAND, TAKEOFF; infinity never
    nan_param4 = item.command in (r.MAV_CMD_NAV_WAYPOINT, r.MAV_CMD_NAV_LAND, r.MAV_CMD_NAV_TAKEOFF)
    for i, p in enumerate((item.param1, item.param2, item.param3, item.param4)):
        if math.isinf(p) or (math.isnan(p) and not (i == 3 and nan_param4)):
            return (r.MAV_MISSION_INVALID_PARAM1, r.MAV_MISSION_INVALID_PARAM2, r.MAV_MISSION_INVALID_PARAM3,
                    r.MAV_MISSION_INVALID_PARAM4)[i]
    positional = item.command in POSITIONAL or item.mission_type != MISSION
    if positional:
        if item.frame not in POSITION_FRAMES:
            return r.MAV_MISSION_UNSUPPORTED_FRAME
        if item.frame == r.MAV_FRAME_LOCAL_NED:
            if abs(item.x) > 50_000 * 1e4:
                return r.MAV_MISSION_INVALID_PARAM5_X
            if abs(item.y) > 50_000 * 1e4:
                return r.MAV_MISSION_INVALID_PARAM6_Y
        else:
            if not -90e7 <= item.x <= 90e7:
                return r.MAV_MISSION_INVALID_PARAM5_X
            if not -180e7 <= item.y <= 180e7:
                return r.MAV_MISSION_INVALID_PARAM6_Y
        if not (math.isfinite(item.z) and abs(item.z) < LOCATION_ALT_MAX_M):
            return r.MAV_MISSION_INVALID_PARAM7
    elif item.frame not in POSITION_FRAMES | {r.MAV_FRAME_MISSION}:
        return r.MAV_MISSION_UNSUPPORTED_FRAME
    # nothing stricter: AP_Mission stores what mavlink_int_to_mission_cmd can convert (a CONDITION_YAW of
    # 640 deg, a negative delay, a DO_JUMP past the end); the executor copes with such values
    return r.MAV_MISSION_ACCEPTED


_INT_FIELDS = {"seq": (0, 65535), "frame": (0, 255), "command": (0, 65535), "current": (0, 255),
               "autocontinue": (0, 255), "x": (-2**31, 2**31 - 1), "y": (-2**31, 2**31 - 1),
               "mission_type": (0, 255)}
_FLOAT_FIELDS = ("param1", "param2", "param3", "param4", "z")


def items_from_stored(raw: object, mission_type: int) -> list[MissionItem]:
    """Stored items (dicts of MISSION_ITEM_INT fields) as MissionItems, each checked as an upload would be
    (field types and ranges, then :func:`validate`); raises ValueError naming the item and the field."""
    if not isinstance(raw, list):
        raise ValueError(f"type {mission_type}: expected a list of items")
    if len(raw) > MAX_ITEMS:
        raise ValueError(f"type {mission_type}: {len(raw)} items, at most {MAX_ITEMS}")
    items = []
    for index, d in enumerate(raw):
        where = f"type {mission_type} item {index}"
        if not isinstance(d, dict) or set(d) != set(MissionItem.__dataclass_fields__):
            raise ValueError(f"{where}: expected exactly the fields {', '.join(MissionItem.__dataclass_fields__)}")
        for name, (lo, hi) in _INT_FIELDS.items():
            v = d[name]
            if isinstance(v, bool) or not isinstance(v, int) or not lo <= v <= hi:
                raise ValueError(f"{where}: {name} {v!r} is not a whole number in {lo}..{hi}")
        for name in _FLOAT_FIELDS:
            if isinstance(d[name], bool) or not isinstance(d[name], (int, float)):
                raise ValueError(f"{where}: {name} {d[name]!r} is not a number")
        item = MissionItem.from_dict(d)
        if item.seq != index or item.mission_type != mission_type:
            raise ValueError(f"{where}: seq {item.seq} / mission_type {item.mission_type} out of place")
        result = validate(item, len(raw))
        if result != mavlink.MAV_MISSION_ACCEPTED:
            entry = mavlink.enums["MAV_MISSION_RESULT"].get(result)
            raise ValueError(f"{where}: refused as an upload would be ({entry.name if entry else result})")
        items.append(item)
    return items


class MissionStore:
    """The stored flight plan, fence and rally points, with the current mission item."""

    def __init__(self, storage: MissionStorage | None = None) -> None:
        self.storage = storage
        self.items: dict[int, list[MissionItem]] = {t: [] for t in MISSION_TYPES}
        self.current = 0          # seq of the current mission item (0 = none yet)
        self.version = 0          # bumps on every change (AUTO restarts from the new plan)
        self.warnings: list[str] = []
        # AP_Mission's item 0 is home, written when home is set (at boot here, at arming, by DO_SET_HOME):
        # a cleared mission counts 0 items until then, as ArduCopter's MISSION_COUNT after MISSION_CLEAR_ALL
        self.home_written = True
        if storage is not None:
            self._load()

    def _load(self) -> None:
        """Read the stored plans back through the upload's validators; a bad store is set aside whole."""
        assert self.storage is not None
        data = self.storage.load_missions()
        try:
            loaded = {t: items_from_stored(data.get(str(t), []), t) for t in MISSION_TYPES}
            unknown = set(data) - {str(t) for t in MISSION_TYPES}
            if unknown:
                raise ValueError(f"unknown mission types {sorted(unknown)}")
        except ValueError as exc:
            reject_stored(self.storage, f"saved missions not loaded ({exc}); starting with none", self.warnings)
            return
        self.items = loaded
        self.current = self.first_seq() if self.flight_items() else 0

    def snapshot(self, changes: dict[int, list[MissionItem]] | None = None) -> dict[str, list[dict[str, Any]]]:
        """What the store holds, with ``changes`` (mission type -> items) applied, in stored form."""
        plans = {**self.items, **(changes or {})}
        return {str(t): [i.to_dict() for i in plans[t]] for t in MISSION_TYPES}

    def replace(self, mission_type: int, items: list[MissionItem]) -> None:
        """Make ``items`` the plan of ``mission_type`` in memory (saving it is the firmware's business)."""
        self.items[mission_type] = list(items)
        if mission_type == MISSION:
            self.current = self.first_seq() if self.flight_items() else 0
        self.version += 1

    def count(self, mission_type: int) -> int:
        return len(self.items[mission_type])

    def first_seq(self) -> int:
        """Seq of the first item to fly: 1 after a home placeholder, else 0."""
        items = self.items[MISSION]
        return 1 if items and is_home_slot(items[0]) else 0

    def starts_with_takeoff(self) -> bool:
        """AP_Mission::starts_with_takeoff_cmd: the next navigation item from the current one (DO and
        CONDITION items skipped; NAV_DELAY, which AP_Mission also skips, is not flown here) is a NAV_TAKEOFF."""
        for item in self.items[MISSION][max(self.first_seq(), self.current):]:
            if item.is_nav:
                return bool(item.command == mavlink.MAV_CMD_NAV_TAKEOFF)
        return False

    def flight_items(self) -> int:
        """How many items there are to fly (the home placeholder excluded)."""
        return max(0, len(self.items[MISSION]) - self.first_seq())
