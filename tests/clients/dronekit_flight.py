"""A DroneKit 2.9.2 script as users write them (run by tests/test_client_dronekit.py): connect and wait
until ready, arm, simple_takeoff, simple_goto, set a parameter, attribute listeners, RTL until disarmed."""
import collections
import collections.abc
import json
import sys
import time

collections.MutableMapping = collections.abc.MutableMapping      # DroneKit 2.9.2 on Python >= 3.10
from dronekit import LocationGlobalRelative, VehicleMode, connect  # noqa: E402

out = {}


def wait(cond, timeout=120.0):
    end = time.time() + timeout
    while not cond():
        if time.time() > end:
            raise SystemExit(f"timed out; so far {json.dumps(out)}")
        time.sleep(0.05)


v = connect(sys.argv[1], wait_ready=True, timeout=60)
wait(lambda: v.version.major is not None)                        # AUTOPILOT_VERSION, asked for each heartbeat
out["version"] = str(v.version)
out["gps_fix"] = v.gps_0.fix_type
out["param_count"] = len(v.parameters)
out["rate_roll_p"] = v.parameters["ATC_RAT_RLL_P"]
modes = []
v.add_attribute_listener("mode", lambda vehicle, name, mode: modes.append(mode.name))
wait(lambda: v.is_armable)                                        # EKF_STATUS_REPORT flags, GPS fix, mode
v.mode = VehicleMode("GUIDED")
wait(lambda: v.mode.name == "GUIDED")
v.armed = True
wait(lambda: v.armed)
v.simple_takeoff(10)
wait(lambda: v.location.global_relative_frame.alt > 9.5)
home = v.location.global_frame
v.simple_goto(LocationGlobalRelative(home.lat + 0.0002, home.lon, 10))   # MISSION_ITEM, current = 2
wait(lambda: abs((v.location.global_frame.lat - home.lat) * 111319.49 - 22.26) < 0.5 and v.groundspeed < 0.2)
out["north_m"] = (v.location.global_frame.lat - home.lat) * 111319.49
out["local_north_m"] = v.location.local_frame.north
v.parameters["ATC_RAT_RLL_P"] = 0.25                              # retried until the echo matches
wait(lambda: v.parameters["ATC_RAT_RLL_P"] == 0.25)
out["rate_roll_p_after"] = v.parameters["ATC_RAT_RLL_P"]
v.mode = VehicleMode("RTL")
wait(lambda: not v.armed, timeout=180)
out["final_alt"] = v.location.global_relative_frame.alt
out["final_local"] = [v.location.local_frame.north, v.location.local_frame.east]
out["modes"] = modes
v.close()
print(json.dumps(out))
