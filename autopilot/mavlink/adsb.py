"""ADS-B traffic from a link: ADSB_VEHICLE from any system (a transceiver on a MAVLink port, a ground station
relaying traffic) goes to AP_ADSB as the receiver's own reports do (:meth:`autopilot.adsb.Adsb.handle_report`),
when ADSB_TYPE has the receiver on; nothing is answered (GCS_MAVLINK::handle_adsb_message).  The vehicle's
avoidance answers a threat with COLLISION to every link (:mod:`autopilot.copter.avoidance_adsb`)."""

from __future__ import annotations

from autopilot.hal import TrafficReport
from autopilot.mavlink.codec import Message
from autopilot.mavlink.context import Context


def _text(value: object) -> str:
    if isinstance(value, bytes):
        value = value.decode("ascii", "replace")
    return str(value).split("\0", 1)[0]


def handle_ADSB_VEHICLE(ctx: Context, msg: Message) -> list[Message]:
    # (every field is an integer of its wire type, decoded so: any value of it is a report AP_ADSB judges)
    ctx.fw.traffic_report(TrafficReport(
        int(msg.ICAO_address), int(msg.lat), int(msg.lon), int(msg.altitude), int(msg.heading),
        int(msg.hor_velocity), int(msg.ver_velocity), int(msg.flags), int(msg.tslc), int(msg.altitude_type),
        _text(msg.callsign), int(msg.emitter_type), int(msg.squawk)))
    return []


HANDLERS = {
    "ADSB_VEHICLE": handle_ADSB_VEHICLE,
}
