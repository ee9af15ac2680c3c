"""AP_ADSB, ADS-B in: the aircraft an ADS-B receiver hears, kept as ArduPilot keeps them for AP_Avoidance.

Every report -- from the HAL's receiver (:class:`autopilot.hal.TrafficReceiver`, read by the 10 Hz update)
or an ADSB_VEHICLE from any MAVLink link -- goes through :meth:`Adsb.handle_report`, AP_ADSB's
``handle_adsb_vehicle``: a report without valid coordinates and altitude, at latitude and longitude 0, beyond
ADSB_LIST_RADIUS or ADSB_LIST_ALT of us, with an address past 24 bits, with our own ADSB_ICAO_ID, or heard
more than 5 s ago (its ``tslc``) is ignored, and the aircraft dropped if it was kept; a known address is
updated; a new one added while there is room (ADSB_LIST_MAX), else in place of the farthest one if it is
nearer.  An aircraft unheard for 5 s is dropped.  Each accepted report is also a sample for AP_Avoidance
(:mod:`autopilot.avoidance`).  ADSB_TYPE 0 (the default) keeps nothing: the list is made at the first update
with a type set (as AP_ADSB's init, reports before it are not kept) and freed when it goes back to 0, or
when ADSB_LIST_MAX changes.

Departure: ArduPilot handles a transceiver's ADSB_VEHICLE as the MAVLink message arrives (at most a loop
period after the radio heard it); the HAL's receiver here is read by the 10 Hz update, so a report reaches
the list up to 100 ms later -- within the 1 s the swarm's traffic is broadcast at.
"""

from __future__ import annotations

from dataclasses import dataclass

from autopilot.geo import Location, distance_m
from autopilot.hal import ADSB_VALID_ALTITUDE, ADSB_VALID_COORDS, TrafficReceiver, TrafficReport
from autopilot.params import ParamSource

VEHICLE_TIMEOUT_US = 5_000_000       # VEHICLE_TIMEOUT_MS: unheard this long, an aircraft is dropped
LIST_SIZE_DEFAULT, LIST_SIZE_MAX = 25, 100
REQUIRED_POSITION = ADSB_VALID_COORDS | ADSB_VALID_ALTITUDE


@dataclass(frozen=True, slots=True)
class Tracked:
    """An aircraft kept: its last report and when it was heard [us of the vehicle's time]."""

    report: TrafficReport
    last_update_us: int

    def location(self) -> tuple[float, float, float]:
        """(latitude, longitude [deg], altitude [m]) of the report (AP_ADSB::get_location)."""
        r = self.report
        return r.lat_e7 * 1e-7, r.lon_e7 * 1e-7, r.altitude_mm * 1e-3


class Adsb:
    def __init__(self) -> None:
        self.vehicles: list[Tracked] | None = None      # None: not enabled (AP_ADSB's in_state.vehicle_list)
        self.list_size = 0
        self.samples: list[Tracked] = []                # accepted reports, for AP_Avoidance's next update
        self.my_loc: Location | None = None             # where we are (None: no position)
        self._furthest_index, self._furthest_distance = 0, 0.0
        self.reports_ignored = 0

    @property
    def enabled(self) -> bool:
        return self.vehicles is not None

    # --- the 10 Hz update ---------------------------------------------------------------------
    def update(self, params: ParamSource, my_loc: Location | None, now_us: int,
               receiver: TrafficReceiver | None) -> None:
        """AP_ADSB::update: our position kept, the list made or freed as ADSB_TYPE and ADSB_LIST_MAX say,
        the aircraft unheard for 5 s dropped, then what the receiver heard taken."""
        self.my_loc = my_loc
        if int(params["ADSB_TYPE"]) == 0:
            self.vehicles = None
            if receiver is not None:
                receiver.reports()                     # (nothing listens: what the radio heard is lost)
            return
        size = int(params["ADSB_LIST_MAX"])
        size = size if 1 <= size <= LIST_SIZE_MAX else LIST_SIZE_DEFAULT      # (init's reset of an invalid one)
        if self.vehicles is None:                      # init
            self.list_size = size
            self.vehicles = []
            self._furthest_index, self._furthest_distance = 0, 0.0
            return
        if self.list_size != size:
            self.vehicles = None                       # (made again at the next update)
            return
        index = 0
        while index < len(self.vehicles):
            if now_us - self.vehicles[index].last_update_us > VEHICLE_TIMEOUT_US:
                self._delete(index)
            else:
                index += 1
        if receiver is not None:
            for report in receiver.reports():
                self.handle_report(report, now_us, params)

    # --- a report -----------------------------------------------------------------------------
    def handle_report(self, report: TrafficReport, now_us: int, params: ParamSource) -> None:
        """AP_ADSB::handle_adsb_vehicle (see the module's docstring)."""
        vehicles = self.vehicles
        if vehicles is None:
            return                                     # (not enabled: nothing is kept)
        vehicle = Tracked(report, now_us - report.tslc_s * 1_000_000)
        lat, lon, alt = vehicle.location()
        me = self.my_loc
        distance = 0.0 if me is None else distance_m(me.lat_deg, me.lon_deg, lat, lon)
        radius, alt_limit = params["ADSB_LIST_RADIUS"], params["ADSB_LIST_ALT"]
        out_of_range = radius > 0 and me is not None and distance > radius
        out_of_range_alt = alt_limit > 0 and me is not None and abs(alt - me.alt_amsl) > alt_limit
        own = int(params["ADSB_ICAO_ID"])
        index = next((i for i, v in enumerate(vehicles) if v.report.icao_address == report.icao_address), -1)
        if ((report.lat_e7 == 0 and report.lon_e7 == 0) or out_of_range or out_of_range_alt
                or (own > 0 and own == report.icao_address) or report.icao_address > 0xFFFFFF
                or not report.flags & REQUIRED_POSITION or now_us - vehicle.last_update_us > VEHICLE_TIMEOUT_US):
            self.reports_ignored += 1
            if index >= 0:
                self._delete(index)
            return
        if index >= 0:
            vehicles[index] = vehicle
        elif len(vehicles) < self.list_size:
            vehicles.append(vehicle)
        elif me is None:
            self._furthest_index, self._furthest_distance = 0, 0.0
        else:
            if self._furthest_distance <= 0.0:
                self._determine_furthest()
            if distance < self._furthest_distance:        # nearer than the farthest: in its place
                vehicles[self._furthest_index] = vehicle
                self._furthest_index, self._furthest_distance = 0, 0.0
            else:
                return
        self.samples.append(vehicle)

    def take_samples(self) -> list[Tracked]:
        """The reports accepted since the last call (AP_ADSB::next_sample, all of them)."""
        samples, self.samples = self.samples, []
        return samples

    def _determine_furthest(self) -> None:
        assert self.vehicles is not None and self.my_loc is not None
        me = self.my_loc
        best, best_index = 0.0, 0
        for i, v in enumerate(self.vehicles):
            lat, lon, _ = v.location()
            d = distance_m(me.lat_deg, me.lon_deg, lat, lon)
            if best < d or i == 0:
                best, best_index = d, i
        self._furthest_index, self._furthest_distance = best_index, best

    def _delete(self, index: int) -> None:
        """AP_ADSB::delete_vehicle: the last one moved into its place."""
        vehicles = self.vehicles
        assert vehicles is not None
        if index == self._furthest_index and self._furthest_distance > 0.0:
            self._furthest_index, self._furthest_distance = 0, 0.0
        last = vehicles.pop()
        if index < len(vehicles):
            vehicles[index] = last
