"""Several vehicles at once: start N emulators with --instance, fly them into a line abreast, land them.

    python examples/several_vehicles.py                    # starts 3 vehicles itself, at 1x real time
    python examples/several_vehicles.py --count 4 --speedup 5
    python examples/several_vehicles.py --no-start         # you started `xquad-sitl --instance 0..2` yourself

Instance N (0..9) takes system id N+1, sends to udp:127.0.0.1:14550+10N (ground stations, this script)
and 14540+N (MAVSDK), serves TCP on 5760+10N, and keeps its parameters in eeprom-N.parm.
"""
import argparse
import subprocess
import sys
import tempfile

from pymavlink import mavutil

L = mavutil.mavlink
PREARM = L.MAV_SYS_STATUS_PREARM_CHECK

ap = argparse.ArgumentParser()
ap.add_argument("--count", type=int, default=3)
ap.add_argument("--first-instance", type=int, default=0, help="instance number of the first vehicle")
ap.add_argument("--speedup", type=float, default=1.0)
ap.add_argument("--no-start", action="store_true", help="connect to emulators that are already running")
args = ap.parse_args()
instances = range(args.first_instance, args.first_instance + args.count)

procs, workdir = [], tempfile.TemporaryDirectory(prefix="xquad-fleet-")
if not args.no_start:
    for n in instances:                      # the same command a user types, once per vehicle
        procs.append(subprocess.Popen([sys.executable, "-m", "sitl", "--instance", str(n), "--quiet", "--no-log",
                                       "--speedup", str(args.speedup), "--workdir", workdir.name]))
try:
    fleet = {}
    for n in instances:
        m = mavutil.mavlink_connection(f"udpin:127.0.0.1:{14550 + 10 * n}", source_system=255)
        m.wait_heartbeat()
        print(f"instance {n}: system id {m.target_system} on port {14550 + 10 * n}")
        fleet[n] = m

    for i, m in enumerate(fleet.values()):   # each vehicle has its own link: commands reach one vehicle only
        m.recv_match(type="SYS_STATUS", blocking=True,
                     condition=f"SYS_STATUS.onboard_control_sensors_health & {PREARM}")
        m.set_mode("GUIDED")
        m.arducopter_arm()
        m.motors_armed_wait()
        m.mav.command_long_send(m.target_system, m.target_component, L.MAV_CMD_NAV_TAKEOFF,
                                0, 0, 0, 0, 0, 0, 0, 5 + 2 * i)          # staggered altitudes

    for i, m in enumerate(fleet.values()):
        alt = 5 + 2 * i
        m.recv_match(type="LOCAL_POSITION_NED", blocking=True, condition=f"LOCAL_POSITION_NED.z < {-(alt - 0.3)}")
        # line abreast: all 15 m north, 8 m apart east-west (each vehicle's NED origin is its own home)
        m.mav.set_position_target_local_ned_send(0, m.target_system, m.target_component, L.MAV_FRAME_LOCAL_NED,
                                                 0b0000_1101_1111_1000, 15.0, 8.0 * i, -alt, 0, 0, 0, 0, 0, 0, 0, 0)

    for i, (n, m) in enumerate(fleet.items()):
        p = m.recv_match(type="LOCAL_POSITION_NED", blocking=True,
                         condition=f"abs(LOCAL_POSITION_NED.x - 15) + abs(LOCAL_POSITION_NED.y - {8.0 * i}) < 0.3")
        print(f"instance {n}: in position, north {p.x:.1f} m, east {p.y:.1f} m, altitude {-p.z:.1f} m")
        m.set_mode("LAND")
    for n, m in fleet.items():
        m.motors_disarmed_wait()
        print(f"instance {n}: landed and disarmed")
finally:
    for proc in procs:
        proc.terminate()
        proc.wait(timeout=20)
    workdir.cleanup()
