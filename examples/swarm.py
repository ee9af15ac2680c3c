"""A swarm in one process: `xquad-sitl --count N`, every vehicle's telemetry on one UDP port, each commanded
on its own TCP port; all take off, fly 15 m north and land.

    python examples/swarm.py                      # starts `xquad-sitl --count 3 --auto-offset-line 90,8` itself
    python examples/swarm.py --count 5 --speedup 5
    python examples/swarm.py --no-start           # you started `xquad-sitl --count 3 ...` yourself

Vehicle i (instance i: --first-instance and on) has system id i + 1 and serves TCP on 5760 + 10 i; all send to udp:127.0.0.1:14550
(QGroundControl's and MAVProxy's port: one ground station sees every system id there).  A pymavlink
connection answers whoever sent last, so this script watches the swarm on the shared port and commands each
vehicle on its own TCP link.
"""
import argparse
import subprocess
import sys
import tempfile
import time

from pymavlink import mavutil

L = mavutil.mavlink
PREARM = L.MAV_SYS_STATUS_PREARM_CHECK

ap = argparse.ArgumentParser()
ap.add_argument("--count", type=int, default=3)
ap.add_argument("--speedup", type=float, default=1.0)
ap.add_argument("--port", type=int, default=14550, help="the shared UDP port the swarm sends to")
ap.add_argument("--first-instance", type=int, default=0, help="instance number of the first vehicle")
ap.add_argument("--no-start", action="store_true", help="connect to a swarm that is already running")
args = ap.parse_args()

proc, workdir = None, tempfile.TemporaryDirectory(prefix="xquad-swarm-")
watch = mavutil.mavlink_connection(f"udpin:127.0.0.1:{args.port}", source_system=255)
if not args.no_start:                          # the command a user types: one process, N vehicles
    proc = subprocess.Popen([sys.executable, "-m", "sitl", "--count", str(args.count), "--auto-offset-line", "90,8",
                             "--instance", str(args.first_instance),
                             "--quiet", "--no-log", "--speedup", str(args.speedup), "--workdir", workdir.name,
                             "--out", f"udp:127.0.0.1:{args.port}"])
try:
    seen = set()
    while len(seen) < args.count:               # every system id on the one shared port
        hb = watch.recv_match(type="HEARTBEAT", blocking=True, timeout=30)
        if hb is None:
            sys.exit("no heartbeat on the shared port")
        seen.add(hb.get_srcSystem())
    print(f"shared port {args.port}: system ids {sorted(seen)}")

    links = {}
    for i in range(args.first_instance, args.first_instance + args.count):
        port = 5760 + 10 * i
        for _ in range(50):                      # (the TCP server may still be coming up)
            try:
                m = mavutil.mavlink_connection(f"tcp:127.0.0.1:{port}", source_system=255)
                break
            except OSError:
                time.sleep(0.1)
        m.wait_heartbeat()
        print(f"vehicle {i}: system id {m.target_system} on tcp port {port}")
        links[i] = m

    for m in links.values():                     # each vehicle's own link: commands reach that one only
        m.recv_match(type="SYS_STATUS", blocking=True,
                     condition=f"SYS_STATUS.onboard_control_sensors_health & {PREARM}")
        m.set_mode("GUIDED")
        m.arducopter_arm()
        m.motors_armed_wait()
        m.mav.command_long_send(m.target_system, m.target_component, L.MAV_CMD_NAV_TAKEOFF, 0, 0, 0, 0, 0, 0, 0, 6)
    for m in links.values():
        m.recv_match(type="LOCAL_POSITION_NED", blocking=True, condition="LOCAL_POSITION_NED.z < -5.7")
        m.mav.set_position_target_local_ned_send(0, m.target_system, m.target_component, L.MAV_FRAME_LOCAL_NED,
                                                 0b0000_1101_1111_1000, 15.0, 0.0, -6.0, 0, 0, 0, 0, 0, 0, 0, 0)
    for i, m in links.items():
        p = m.recv_match(type="GLOBAL_POSITION_INT", blocking=True,
                         condition="GLOBAL_POSITION_INT.relative_alt > 5500")
        q = m.recv_match(type="LOCAL_POSITION_NED", blocking=True,
                         condition="abs(LOCAL_POSITION_NED.x - 15) < 0.5")
        print(f"vehicle {i}: 15 m north of its home, lat {p.lat / 1e7:.6f} lon {p.lon / 1e7:.6f}, "
              f"north {q.x:.1f} m, altitude {-q.z:.1f} m")
        m.set_mode("LAND")
    for i, m in links.items():
        m.motors_disarmed_wait()
        print(f"vehicle {i}: landed and disarmed")
finally:
    if proc is not None:
        proc.terminate()
        proc.wait(timeout=20)
    workdir.cleanup()
