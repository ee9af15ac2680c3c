"""Upload a mission and fly it in AUTO -- the MAVLink mission protocol by hand, with pymavlink.

    xquad-sitl                           # terminal 1
    python examples/mission.py           # terminal 2 (or pass a connection string, e.g. udpin:0.0.0.0:14560)

The plan: take off to 10 m, a waypoint 30 m north (wait 2 s there), one 30 m north-east at 15 m,
slow down to 3 m/s, one 30 m east, then return to launch, land and disarm.
"""
import math
import sys

from pymavlink import mavutil

L = mavutil.mavlink
m = mavutil.mavlink_connection(sys.argv[1] if len(sys.argv) > 1 else "udpin:0.0.0.0:14550")
m.wait_heartbeat()
m.recv_match(type="SYS_STATUS", blocking=True,                       # pre-arm checks pass (EKF ready, home set)
             condition=f"SYS_STATUS.onboard_control_sensors_health & {L.MAV_SYS_STATUS_PREARM_CHECK}")
home = m.recv_match(type="GLOBAL_POSITION_INT", blocking=True)
lat0, lon0 = home.lat * 1e-7, home.lon * 1e-7


def offset(north_m: float, east_m: float) -> tuple[int, int]:
    """lat, lon [degE7] of a point north/east of home (flat earth, fine for a few km)."""
    return (round((lat0 + north_m / 111319.49) * 1e7),
            round((lon0 + east_m / (111319.49 * math.cos(math.radians(lat0)))) * 1e7))


def item(seq, command, params=(0, 0, 0, 0), north=0.0, east=0.0, alt=0.0):
    lat, lon = offset(north, east) if (north or east) else (0, 0)
    return m.mav.mission_item_int_encode(                              # current 0, autocontinue 1
        m.target_system, m.target_component, seq, L.MAV_FRAME_GLOBAL_RELATIVE_ALT_INT, command, 0, 1,
        *params, lat, lon, alt)


plan = [
    item(0, L.MAV_CMD_NAV_WAYPOINT),                                   # seq 0 is home: ArduPilot ignores it
    item(1, L.MAV_CMD_NAV_TAKEOFF, alt=10),
    item(2, L.MAV_CMD_NAV_WAYPOINT, (2, 0, 0, float("nan")), north=30, alt=10),   # param1: hold 2 s
    item(3, L.MAV_CMD_NAV_WAYPOINT, north=30, east=30, alt=15),
    item(4, L.MAV_CMD_DO_CHANGE_SPEED, (1, 3, -1, 0)),                  # ground speed 3 m/s from here on
    item(5, L.MAV_CMD_NAV_WAYPOINT, east=30, alt=15),
    item(6, L.MAV_CMD_NAV_RETURN_TO_LAUNCH),
]

# Upload: MISSION_COUNT, then answer each MISSION_REQUEST(_INT) with its item, until MISSION_ACK.
m.mav.mission_count_send(m.target_system, m.target_component, len(plan))
while True:
    msg = m.recv_match(type=["MISSION_REQUEST_INT", "MISSION_REQUEST", "MISSION_ACK"], blocking=True)
    if msg.get_type() == "MISSION_ACK":
        if msg.type != L.MAV_MISSION_ACCEPTED:
            sys.exit(f"mission refused: {L.enums['MAV_MISSION_RESULT'][msg.type].name}")
        break
    m.mav.send(plan[msg.seq])
print(f"uploaded {len(plan)} items")

# Fly: arm in GUIDED, switch to AUTO and start the mission (ArduCopter waits for MISSION_START on the ground).
m.set_mode("GUIDED")
m.arducopter_arm()
m.motors_armed_wait()
m.set_mode("AUTO")
m.recv_match(type="HEARTBEAT", blocking=True, condition=f"HEARTBEAT.custom_mode == {m.mode_mapping()['AUTO']}")
m.mav.command_long_send(m.target_system, m.target_component, L.MAV_CMD_MISSION_START, 0, 0, 0, 0, 0, 0, 0, 0)

while True:
    msg = m.recv_match(type=["MISSION_ITEM_REACHED", "STATUSTEXT", "HEARTBEAT"], blocking=True)
    if msg.get_type() == "MISSION_ITEM_REACHED":
        print(f"reached item {msg.seq}")
    elif msg.get_type() == "STATUSTEXT":
        print(f"vehicle says: {msg.text}")
    elif msg.get_srcSystem() == m.target_system and not msg.base_mode & L.MAV_MODE_FLAG_SAFETY_ARMED:
        break
print(f"mission flown: landed and disarmed in {m.flightmode}")
