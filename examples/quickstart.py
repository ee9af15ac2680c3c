"""Take off to 10 m and fly to a point 20 m north, 10 m east -- an ordinary pymavlink script."""
import sys

from pymavlink import mavutil

m = mavutil.mavlink_connection(sys.argv[1] if len(sys.argv) > 1 else "udpin:0.0.0.0:14550")
m.wait_heartbeat()
m.set_mode("GUIDED")
m.arducopter_arm()
m.motors_armed_wait()
m.mav.command_long_send(m.target_system, m.target_component, mavutil.mavlink.MAV_CMD_NAV_TAKEOFF, 0, 0, 0, 0, 0, 0, 0, 10)
while m.recv_match(type="LOCAL_POSITION_NED", blocking=True).z > -9.5:
    pass
m.mav.set_position_target_local_ned_send(0, m.target_system, m.target_component, mavutil.mavlink.MAV_FRAME_LOCAL_NED,
                                         3576, 20, 10, -10, 0, 0, 0, 0, 0, 0, 0, 0)
while (p := m.recv_match(type="LOCAL_POSITION_NED", blocking=True)) and abs(p.x - 20) + abs(p.y - 10) > 0.5:
    pass
print(f"arrived at north {p.x:.1f} m, east {p.y:.1f} m, altitude {-p.z:.1f} m")
