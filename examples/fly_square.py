"""Take off to 10 m, fly a 20 m square, come back and land -- with pymavlink, as against ArduCopter SITL.

    xquad-sitl                                   # terminal 1: the vehicle (sends to udp:127.0.0.1:14550)
    python examples/fly_square.py                # terminal 2: this script
    python examples/fly_square.py udpin:0.0.0.0:14560    # the vehicle of `xquad-sitl --instance 1`
"""
import sys

from pymavlink import mavutil

SIDE_M, ALT_M = 20.0, 10.0
CORNERS = [(SIDE_M, 0.0), (SIDE_M, SIDE_M), (0.0, SIDE_M), (0.0, 0.0)]     # north, east [m] from home

m = mavutil.mavlink_connection(sys.argv[1] if len(sys.argv) > 1 else "udpin:0.0.0.0:14550")
m.wait_heartbeat()                              # also learns the vehicle's system and component ids
print(f"connected to system {m.target_system}")

# Wait until the pre-arm checks pass (the EKF needs a few seconds after boot), as SYS_STATUS reports them.
PREARM = mavutil.mavlink.MAV_SYS_STATUS_PREARM_CHECK
m.recv_match(type="SYS_STATUS", blocking=True, condition=f"SYS_STATUS.onboard_control_sensors_health & {PREARM}")

m.set_mode("GUIDED")
m.arducopter_arm()
m.motors_armed_wait()
m.mav.command_long_send(m.target_system, m.target_component, mavutil.mavlink.MAV_CMD_NAV_TAKEOFF,
                        0, 0, 0, 0, 0, 0, 0, ALT_M)


def fly_to(north: float, east: float, down: float) -> None:
    """A GUIDED position target (local NED from home), then wait until we are there and nearly stopped."""
    m.mav.set_position_target_local_ned_send(
        0, m.target_system, m.target_component, mavutil.mavlink.MAV_FRAME_LOCAL_NED,
        0b0000_1101_1111_1000,                   # type_mask: use position only (ignore velocity, accel, yaw)
        north, east, down, 0, 0, 0, 0, 0, 0, 0, 0)
    while True:
        p = m.recv_match(type="LOCAL_POSITION_NED", blocking=True)
        if abs(p.x - north) < 0.2 and abs(p.y - east) < 0.2 and abs(p.z - down) < 0.2 and abs(p.vx) + abs(p.vy) < 0.2:
            print(f"  at north {p.x:6.2f} m, east {p.y:6.2f} m, altitude {-p.z:5.2f} m")
            return


m.recv_match(type="LOCAL_POSITION_NED", blocking=True, condition=f"LOCAL_POSITION_NED.z < {-(ALT_M - 0.3)}")
print(f"took off to {ALT_M:g} m")
for north, east in CORNERS:
    fly_to(north, east, -ALT_M)

m.set_mode("LAND")
m.motors_disarmed_wait()                         # ArduCopter disarms by itself once landed
print("landed and disarmed")
