"""AP_Avoidance: the ADS-B traffic as obstacles, their threat, and what the vehicle does about the worst.

Every obstacle (an aircraft AP_ADSB accepted, :mod:`autopilot.adsb`) is kept by its address with its
location and velocity (AVD_OBS_MAX of them, an older one replaced by a newer).  At each 10 Hz update its
threat is found from both vehicles' positions and velocities as ArduPilot's ``update_threat_level``: the
closest horizontal approach within AVD_F_TIME (plus the report's age, whole seconds) nearer than AVD_F_DIST_XY
is HIGH, else within AVD_W_TIME nearer than AVD_W_DIST_XY LOW; then a vertical separation beyond
AVD_W_DIST_Z makes it none, beyond AVD_F_DIST_Z LOW (:func:`closest_approach_d`); an obstacle unheard for 5 s
is none.  The most serious
(highest level, then the soonest approach) is the threat: HIGH triggers AVD_F_ACTION through the vehicle's
:meth:`Avoidance.handle_avoidance` (only reported below AVD_F_ALT_MIN AMSL), the level rises at once and
falls no faster than every 2 s, and leaving HIGH runs AVD_F_RCVRY (:meth:`Avoidance.handle_recovery`).  The
ground stations hear of the threat once a second (COLLISION), and for 5 s after it clears.

The vehicle's part -- the actions, the recovery, the COLLISION message -- is ArduCopter's
(:mod:`autopilot.copter.avoidance_adsb`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from autopilot.adsb import Adsb
from autopilot.geo import Location, distance_m, distance_ne
from autopilot.hal import Vec3
from autopilot.params import ParamSource

MAX_OBSTACLE_AGE_MS = 5000
STATE_RECOVERY_TIME_MS = 2000       # AP_AVOIDANCE_STATE_RECOVERY_TIME_MS: no faster down a level than this
GCS_NOTIFY_INTERVAL_MS = 1000
GCS_CLEARED_MESSAGES_MS = 5000      # reports go on this long after a threat clears
LOW_VELOCITY_THRESHOLD = 1.0        # [m/s] an obstacle slower than this is fled directly, not perpendicularly
UINT32 = 0xFFFFFFFF

# MAV_COLLISION_THREAT_LEVEL, MAV_COLLISION_ACTION, MAV_COLLISION_SRC
THREAT_NONE, THREAT_LOW, THREAT_HIGH = 0, 1, 2
(ACTION_NONE, ACTION_REPORT, ACTION_ASCEND_OR_DESCEND, ACTION_MOVE_HORIZONTALLY, ACTION_MOVE_PERPENDICULAR,
 ACTION_RTL, ACTION_HOVER) = range(7)
SRC_ADSB = 0
# AVD_F_RCVRY
REMAIN_IN_AVOID_ADSB, RESUME_PREVIOUS_FLIGHTMODE, RECOVERY_RTL, RESUME_IF_AUTO_ELSE_LOITER = range(4)


@dataclass(slots=True)
class Obstacle:
    src: int
    src_id: int
    timestamp_ms: int
    lat_deg: float
    lon_deg: float
    alt_m: float               # AMSL
    vel_ned: Vec3
    threat_level: int = THREAT_NONE
    closest_approach_ne_m: float = 0.0
    closest_approach_d_m: float = 0.0
    time_to_closest_approach_s: float = 0.0
    distance_to_closest_approach_m: float = 0.0
    last_gcs_report_ms: int = 0


def closest_distance_radial_point(w: tuple[float, float], p: tuple[float, float]) -> float:
    """Vector2::closest_distance_between_radial_and_point: the distance from ``p`` to the segment from the
    origin to ``w``."""
    l2 = w[0] * w[0] + w[1] * w[1]
    if l2 < 1e-12:
        cx, cy = 0.0, 0.0
    else:
        t = (p[0] * w[0] + p[1] * w[1]) / l2
        t = 0.0 if t < 0.0 else (1.0 if t > 1.0 else t)
        cx, cy = w[0] * t, w[1] * t
    return math.hypot(cx - p[0], cy - p[1])


def closest_approach_ne(me: Location, vel_ned: Vec3, ob: Obstacle, horizon_s: int) -> float:
    """The closest the two come horizontally within ``horizon_s``, at constant velocities [m]."""
    dv = (ob.vel_ned[0] - vel_ned[0], ob.vel_ned[1] - vel_ned[1])
    dp = distance_ne(ob.lat_deg, ob.lon_deg, me.lat_deg, me.lon_deg)
    return closest_distance_radial_point((dv[0] * horizon_s, dv[1] * horizon_s), dp)


def closest_approach_d(me: Location, ob: Obstacle) -> float:
    """The closest the two come vertically [m]: their separation now.  ArduPilot's closest_approach_D_m
    reads as if it projected the vertical velocities over the horizon, but ArduCopter SITL (4.7.0-dev,
    asked 2026-12-24 with ADSB_VEHICLE traffic) reports the separation now in every case: an obstacle below
    while the vehicle climbs away at 2.5 m/s, one above descending towards it at 2 m/s, one above climbing
    away at 2 m/s (each altitude_minimum_delta followed the separation, never the projection) -- its
    source's first two cases with both vertical velocities zero.  So the horizon does not enter here."""
    return abs(ob.alt_m - me.alt_amsl)


class Avoidance:
    """AP_Avoidance (see the module's docstring); the vehicle's class gives :meth:`handle_avoidance`,
    :meth:`handle_recovery` and :meth:`notify`."""

    def __init__(self) -> None:
        self.obstacles: list[Obstacle] | None = None      # None: not enabled (not allocated)
        self.obstacles_max = 0
        self.threat_level = THREAT_NONE
        self.latest_action = ACTION_NONE
        self._last_state_change_ms = 0
        self._cleared_first_sent_ms = UINT32
        self._most_serious = -1

    # --- the vehicle's part --------------------------------------------------------------------------
    def handle_avoidance(self, obstacle: Obstacle, action: int) -> int:
        """Act on the most serious threat; returns the action taken."""
        raise NotImplementedError

    def handle_recovery(self, recovery: int) -> None:
        """The fail threat has cleared (or avoidance was switched off)."""
        raise NotImplementedError

    def notify(self, obstacle: Obstacle, action: int) -> None:
        """Tell every ground station of ``obstacle`` (COLLISION)."""
        raise NotImplementedError

    # --- the 10 Hz update --------------------------------------------------------------------------------
    def check_startup(self, params: ParamSource) -> bool:
        if not params["AVD_ENABLE"]:
            if self.obstacles is not None:
                self.obstacles = None                          # (deinit: recovery as if RTL were asked)
                self.handle_recovery(RECOVERY_RTL)
            return False
        if self.obstacles is None:
            self.obstacles = []
            self.obstacles_max = max(1, int(params["AVD_OBS_MAX"]))
            self._last_state_change_ms = 0
            self.threat_level = THREAT_NONE
            self._cleared_first_sent_ms = UINT32
            self._most_serious = -1
        return True

    def update(self, params: ParamSource, adsb: Adsb, me: Location | None, vel_ned: Vec3 | None,
               now_ms: int) -> None:
        """AP_Avoidance::update: the samples AP_ADSB accepted added, every threat found, the worst acted on
        and reported.  ``me``, ``vel_ned``: our location and velocity (None: not known)."""
        if not self.check_startup(params):
            adsb.take_samples()
            return
        if adsb.enabled:
            for sample in adsb.take_samples():
                r = sample.report
                lat, lon, alt = sample.location()
                cog, speed = math.radians(r.heading_cdeg * 0.01), r.hor_velocity_cms * 0.01
                self.add_obstacle(sample.last_update_us // 1000, SRC_ADSB, r.icao_address, lat, lon, alt,
                                  (speed * math.cos(cog), speed * math.sin(cog), -r.ver_velocity_cms * 0.01))
        self._check_for_threats(params, me, vel_ned, now_ms)
        threat = self.most_serious_threat()
        self._handle_avoidance_local(params, threat, me, now_ms)
        if threat is not None:
            self._gcs_notify(threat, now_ms)

    def add_obstacle(self, timestamp_ms: int, src: int, src_id: int, lat: float, lon: float, alt: float,
                     vel_ned: Vec3) -> None:
        obstacles = self.obstacles
        if obstacles is None:
            return
        index, oldest, oldest_index = -1, None, 0
        for i, ob in enumerate(obstacles):
            if ob.src_id == src_id and ob.src == src:
                index = i
                break
            if oldest is None or ob.timestamp_ms < oldest:
                oldest, oldest_index = ob.timestamp_ms, i
        if index < 0:
            if len(obstacles) < self.obstacles_max:
                obstacles.append(Obstacle(src, src_id, timestamp_ms, lat, lon, alt, vel_ned))
                return
            if oldest is not None and oldest < timestamp_ms:
                index = oldest_index
                obstacles[index] = Obstacle(src, src_id, timestamp_ms, lat, lon, alt, vel_ned)
            return
        ob = obstacles[index]
        ob.lat_deg, ob.lon_deg, ob.alt_m, ob.vel_ned, ob.timestamp_ms = lat, lon, alt, vel_ned, timestamp_ms

    def _update_threat_level(self, params: ParamSource, me: Location, vel_ned: Vec3, ob: Obstacle,
                             now_ms: int) -> None:
        ob.threat_level = THREAT_NONE
        age_ms = now_ms - ob.timestamp_ms
        age_s = max(0, age_ms) // 1000
        fail_t, warn_t = int(params["AVD_F_TIME"]) + age_s, int(params["AVD_W_TIME"]) + age_s
        closest_ne = closest_approach_ne(me, vel_ned, ob, fail_t)
        if closest_ne < params["AVD_F_DIST_XY"]:
            ob.threat_level = THREAT_HIGH
        else:
            closest_ne = closest_approach_ne(me, vel_ned, ob, warn_t)
            if closest_ne < params["AVD_W_DIST_XY"]:
                ob.threat_level = THREAT_LOW
        closest_d = closest_approach_d(me, ob)
        if ob.threat_level != THREAT_NONE:
            if closest_d > params["AVD_W_DIST_Z"]:
                ob.threat_level = THREAT_NONE
            elif closest_d > params["AVD_F_DIST_Z"]:
                ob.threat_level = THREAT_LOW
        if age_ms > MAX_OBSTACLE_AGE_MS:
            ob.threat_level = THREAT_NONE
        ob.closest_approach_ne_m, ob.closest_approach_d_m = closest_ne, closest_d
        current = distance_m(me.lat_deg, me.lon_deg, ob.lat_deg, ob.lon_deg)
        ob.distance_to_closest_approach_m = current - closest_ne
        net = math.hypot(vel_ned[0] - ob.vel_ned[0], vel_ned[1] - ob.vel_ned[1])
        ob.time_to_closest_approach_s = 0.0
        if abs(ob.distance_to_closest_approach_m) > 1e-6 and net > 1e-6:
            ob.time_to_closest_approach_s = ob.distance_to_closest_approach_m / net

    def _check_for_threats(self, params: ParamSource, me: Location | None, vel_ned: Vec3 | None,
                           now_ms: int) -> None:
        obstacles = self.obstacles
        if obstacles is None or me is None or vel_ned is None:
            return                         # (our own position or velocity unknown: the last finding stands)
        self._most_serious = -1
        i = 0
        while i < len(obstacles):
            ob = obstacles[i]
            self._update_threat_level(params, me, vel_ned, ob, now_ms)
            if now_ms - ob.timestamp_ms > MAX_OBSTACLE_AGE_MS:
                if i == len(obstacles) - 1:
                    obstacles.pop()        # (the list shrinks only by its last entry, as ArduPilot's)
                    break
                i += 1
                continue
            if self._more_serious(ob):
                self._most_serious = i
            i += 1

    def _more_serious(self, ob: Obstacle) -> bool:
        if self._most_serious < 0:
            return True
        assert self.obstacles is not None
        current = self.obstacles[self._most_serious]
        if ob.threat_level > current.threat_level:
            return True
        return ob.threat_level == current.threat_level and \
            ob.time_to_closest_approach_s < current.time_to_closest_approach_s

    def most_serious_threat(self) -> Obstacle | None:
        if self.obstacles is None or not 0 <= self._most_serious < len(self.obstacles):
            return None
        return self.obstacles[self._most_serious]

    def current_threat_level(self) -> int:
        threat = self.most_serious_threat()
        return THREAT_NONE if threat is None else threat.threat_level

    def _handle_avoidance_local(self, params: ParamSource, threat: Obstacle | None, me: Location | None,
                                now_ms: int) -> None:
        level, action = THREAT_NONE, ACTION_NONE
        if threat is not None:
            level = threat.threat_level
            if level == THREAT_HIGH:
                action = int(params["AVD_F_ACTION"])
                alt_min = params["AVD_F_ALT_MIN"]
                if action != ACTION_NONE and alt_min > 0 and me is not None and me.alt_amsl < alt_min:
                    action = ACTION_REPORT                    # (close to the ground: report only)
        if level != self.threat_level:
            # up at once, down no faster than every 2 s
            if (now_ms - self._last_state_change_ms) & UINT32 > STATE_RECOVERY_TIME_MS or level > self.threat_level:
                if self.threat_level == THREAT_HIGH:
                    self.handle_recovery(int(params["AVD_F_RCVRY"]))
                    self.latest_action = ACTION_NONE
                self._last_state_change_ms = now_ms
                self.threat_level = level
        if threat is not None and self.threat_level == THREAT_HIGH and action > ACTION_REPORT:
            self.latest_action = self.handle_avoidance(threat, action)

    def _gcs_notify(self, threat: Obstacle, now_ms: int) -> None:
        if threat.threat_level == THREAT_NONE:
            if self._cleared_first_sent_ms == 0:
                self._cleared_first_sent_ms = now_ms
            if (now_ms - self._cleared_first_sent_ms) & UINT32 > GCS_CLEARED_MESSAGES_MS:
                return
        else:
            self._cleared_first_sent_ms = 0
        if (now_ms - threat.last_gcs_report_ms) & UINT32 > GCS_NOTIFY_INTERVAL_MS:
            self.notify(threat, self.latest_action)
            threat.last_gcs_report_ms = now_ms

    def vector_away(self, threat: Obstacle, me: Location) -> tuple[float, float, float] | None:
        """AP_Avoidance::get_vector_perpendicular: the unit vector (north, east, up) away from ``threat``:
        straight away from a slow one, else perpendicular to its velocity; None if there is none."""
        north, east = distance_ne(threat.lat_deg, threat.lon_deg, me.lat_deg, me.lon_deg)
        up = me.alt_amsl - threat.alt_m
        v = threat.vel_ned
        if math.sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]) < LOW_VELOCITY_THRESHOLD:
            vec = (north, east, up)
        else:
            v_neu = (v[0], v[1], -v[2])
            d = north * v_neu[0] + east * v_neu[1] + up * v_neu[2]
            if abs(d) < 1.1920929e-07:
                vec = (north, east, up)
            else:
                k = d / (v_neu[0] ** 2 + v_neu[1] ** 2 + v_neu[2] ** 2)
                vec = (north - v_neu[0] * k, east - v_neu[1] * k, up - v_neu[2] * k)
        length = math.sqrt(vec[0] ** 2 + vec[1] ** 2 + vec[2] ** 2)
        if length == 0.0:
            return None
        return vec[0] / length, vec[1] / length, vec[2] / length
