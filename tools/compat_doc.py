#!/usr/bin/env python3
"""Generate the README's ArduCopter compatibility table, and check it against the code.

    python tools/compat_doc.py           # rewrite the table in README.md
    python tools/compat_doc.py --check   # exit 1 if README.md is out of date or a row disagrees with the code

Every row says what ArduCopter does and how far the emulator follows it: ✓ (as
ArduCopter), partial (what differs is said), ✗ (refused: the ACK or STATUSTEXT
ArduCopter gives for something it lacks).  The status of modes, commands,
mission items, messages handled and streams is checked against the firmware
itself: a row claiming support for something the code lacks, or missing
something the code has, fails the check.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from pymavlink.dialects.v20 import ardupilotmega as mavlink  # noqa: E402
from readme_section import write_or_check  # noqa: E402

from autopilot import mission  # noqa: E402
from autopilot.firmware import Firmware  # noqa: E402
from autopilot.mavlink import gcs, streams  # noqa: E402
from autopilot.mavlink.commands import COMMANDS  # noqa: E402
from autopilot.modes.numbers import ARDUCOPTER_MODES  # noqa: E402

BEGIN, END = "<!-- compat:begin -->", "<!-- compat:end -->"
YES, PARTIAL, NO = "✓", "partial", "✗"

#: mode name -> (status, what differs); the status is checked against the firmware's modes
MODES = {
    "STABILIZE": (YES, "boot mode; throttle curve with mid stick at the hover throttle"),
    "ACRO": (PARTIAL, "body-rate sticks, trainer, expo; no air mode, no ACRO_OPTIONS"),
    "ALT_HOLD": (YES, ""),
    "AUTO": (YES, "the mission items below"),
    "GUIDED": (YES, "position, velocity, acceleration and attitude targets, takeoff; a position target shaped as "
                    "AC_PosControl::input_pos_xyz shapes it (PSC_JERK_XY, WPNAV_ACCEL): the target passes a 1 m move "
                    "by 4.3 % and comes back, as ArduCopter's"),
    "LOITER": (PARTIAL, "sticks to velocity; no LOIT_BRK_* braking shape"),
    "RTL": (YES, "rally points; no terrain following"),
    "CIRCLE": (YES, ""),
    "LAND": (YES, "no precision landing"),
    "DRIFT": (YES, ""),
    "SPORT": (YES, "no SIMPLE mode"),
    "FLIP": (PARTIAL, "roll flips, entered by mode change (no aux switch); pitch flips refused: the Euler model is singular at 90 deg pitch"),
    "AUTOTUNE": (PARTIAL, "ArduPilot master's AC_AutoTune_Multi twitch tests (AUTOTUNE_AXES roll, pitch, Yaw(E), "
                          "Yaw(D); _AGGR, _MIN_D, _GMBK), ATUN/ATDE logged, saved on disarm in the mode; Yaw(E)'s "
                          "Rate D steps skipped (no ATC_RAT_YAW_FLTE to tune); tested at 100 Hz; no "
                          "AUTOTUNE_TEST_GAINS switch"),
    "POSHOLD": (YES, ""),
    "BRAKE": (YES, ""),
    "THROW": (YES, "throw detection, uprighting, height and position hold, THROW_NEXTMODE, THROW_MOT_START, "
                   "THROW_TYPE, THRO logged; SIM_SHOVE_* throws the simulated vehicle"),
    "AVOID_ADSB": (PARTIAL, "entered from a ground station it holds (GUIDED's controller, GUIDED targets refused); "
                            "no ADS-B traffic is simulated, so nothing to avoid"),
    "GUIDED_NOGPS": (YES, ""),
    "SMART_RTL": (YES, ""),
    "FLOWHOLD": (PARTIAL, "refused ('init failed') as on ArduCopter SITL without a flow sensor; no optical flow "
                          "is simulated"),
    "FOLLOW": (YES, "4.5's velocity follower (AP_Follow): GLOBAL_POSITION_INT or FOLLOW_TARGET from FOLL_SYSID, "
                    "FOLL_OFS_*, FOLL_YAW_BEHAVE, FOLL logged"),
    "ZIGZAG": (PARTIAL, "points A/B by RCn_OPTION 61, the automatic pattern by RCn_OPTION 83 (ZIGZ_*); no "
                        "sprayer, no rangefinder altitude"),
    "SYSTEMID": (PARTIAL, "axes 1-13 (angle, rate, mixer, throttle chirps), SIDS/SIDD logged; the recovery axes 4-6 "
                          "fly as 1-3 (no body-frame feed-forward to switch off); no position axes (14+)"),
    "AUTOROTATE": (NO, "\"No such mode 26\", as ArduCopter SITL (a helicopter mode)"),
    "AUTO_RTL": (YES, "the DO_LAND_START nearest the vehicle"),
    "TURTLE": (PARTIAL, "refused ('init failed') as on ArduCopter SITL with SERVO_DSHOT_ESC 0, its default; the "
                        "flip-over is not simulated (the vehicle cannot lie upside down)"),
}

#: MAV_CMD name -> (status, what differs) for COMMAND_LONG / COMMAND_INT; checked against the handlers
COMMAND_ROWS = {
    "COMPONENT_ARM_DISARM": (YES, "force codes 21196 and 2989"),
    "DO_SET_MODE": (YES, ""),
    "NAV_TAKEOFF": (YES, "GUIDED only, as ArduCopter"),
    "NAV_LAND": (YES, ""),
    "NAV_RETURN_TO_LAUNCH": (YES, ""),
    "DO_REPOSITION": (YES, "param1 and param4 ignored, as ArduCopter"),
    "DO_CHANGE_SPEED": (YES, ""),
    "CONDITION_YAW": (YES, ""),
    "DO_SET_HOME": (YES, ""),
    "MISSION_START": (YES, ""),
    "DO_SET_MISSION_CURRENT": (YES, ""),
    "DO_FENCE_ENABLE": (YES, "not saved, as ArduPilot"),
    "DO_SET_SERVO": (YES, "outputs 5-16"),
    "DO_SET_RELAY": (YES, ""),
    "DO_SET_ROI_LOCATION": (YES, ""),
    "DO_SET_ROI": (YES, ""),
    "DO_SET_ROI_NONE": (YES, ""),
    "SET_MESSAGE_INTERVAL": (YES, ""),
    "GET_MESSAGE_INTERVAL": (YES, ""),
    "REQUEST_MESSAGE": (YES, "the messages this firmware builds"),
    "REQUEST_AUTOPILOT_CAPABILITIES": (YES, ""),
    "GET_HOME_POSITION": (YES, ""),
    "DO_SEND_BANNER": (YES, ""),
    "PREFLIGHT_REBOOT_SHUTDOWN": (YES, "reboot only"),
    "DO_PAUSE_CONTINUE": (YES, "AUTO between waypoints, GUIDED"),
    "DO_REPEAT_SERVO": (YES, "toggles against a trim of 1500"),
    "DO_REPEAT_RELAY": (YES, ""),
    "DO_MOTOR_TEST": (YES, "landed only; one motor at a time in test order, percent / PWM / pilot throttle, count and timeout; the HEARTBEAT says armed meanwhile"),
    "DO_FLIGHTTERMINATION": (YES, "param1 > 0.5 disarms at once, flying or not, as ArduCopter without advanced failsafe"),
    "DO_AUX_FUNCTION": (PARTIAL, "mode changes, relays, arm/disarm, disarm, mode-switch reset, ZigZag SaveWP and "
                                 "Auto; other functions FAILED with 'Invalid channel option (N)'"),
    "DO_SET_ROI_SYSID": (NO, "UNSUPPORTED"),
    "DO_LAND_START": (YES, "switches to AUTO_RTL"),
    "DO_GRIPPER": (NO, "UNSUPPORTED"),
    "DO_PARACHUTE": (NO, "UNSUPPORTED"),
    "DO_WINCH": (NO, "UNSUPPORTED"),
    "DO_DIGICAM_CONTROL": (NO, "UNSUPPORTED (no camera)"),
    "DO_MOUNT_CONTROL": (NO, "UNSUPPORTED (no gimbal)"),
    "NAV_LOITER_UNLIM": (NO, "UNSUPPORTED"),
    "PREFLIGHT_CALIBRATION": (NO, "UNSUPPORTED"),
    "PREFLIGHT_STORAGE": (NO, "UNSUPPORTED"),
    "RUN_PREARM_CHECKS": (YES, "the checks run and a failure is said; armed: TEMPORARILY_REJECTED"),
    "BATTERY_RESET": (YES, "battery mask bit 0 (the one battery), charge left [%]; the failsafe judged afresh"),
    "DO_SET_GLOBAL_ORIGIN": (NO, "UNSUPPORTED"),
}

#: mission item name -> (status, what differs); checked against what an upload accepts
MISSION_ROWS = {
    "NAV_WAYPOINT": (YES, "hold time, acceptance radius; altitude 0 keeps the current altitude"),
    "NAV_SPLINE_WAYPOINT": (PARTIAL, "flown as a straight waypoint"),
    "NAV_TAKEOFF": (YES, ""),
    "NAV_LAND": (YES, ""),
    "NAV_RETURN_TO_LAUNCH": (YES, ""),
    "NAV_LOITER_TIME": (YES, ""),
    "NAV_LOITER_TURNS": (YES, ""),
    "NAV_LOITER_UNLIM": (YES, ""),
    "DO_JUMP": (YES, ""),
    "DO_CHANGE_SPEED": (YES, ""),
    "DO_SET_HOME": (YES, ""),
    "DO_SET_SERVO": (YES, ""),
    "DO_SET_RELAY": (YES, ""),
    "DO_SET_ROI_LOCATION": (YES, ""),
    "DO_SET_ROI": (YES, ""),
    "DO_SET_ROI_NONE": (YES, ""),
    "CONDITION_DELAY": (YES, ""),
    "CONDITION_YAW": (YES, ""),
    "CONDITION_DISTANCE": (NO, "MAV_MISSION_UNSUPPORTED"),
    "NAV_DELAY": (NO, "MAV_MISSION_UNSUPPORTED"),
    "NAV_PAYLOAD_PLACE": (NO, "MAV_MISSION_UNSUPPORTED"),
    "DO_LAND_START": (YES, "marks a landing sequence for AUTO_RTL"),
    "DO_REPEAT_SERVO": (YES, ""),
    "DO_REPEAT_RELAY": (YES, ""),
    "DO_DIGICAM_CONTROL": (NO, "MAV_MISSION_UNSUPPORTED"),
    "DO_SET_CAM_TRIGG_DIST": (NO, "MAV_MISSION_UNSUPPORTED"),
    "DO_GRIPPER": (NO, "MAV_MISSION_UNSUPPORTED"),
}

#: microservice -> (status, what differs, the messages it handles); the handled set is checked
SERVICES = {
    "Heartbeat": (YES, "", ("HEARTBEAT",)),
    "Commands": (PARTIAL, "the commands above", ("COMMAND_LONG", "COMMAND_INT", "SET_MODE")),
    "Parameters": (YES, "4.5's names, as the version the vehicle reports (4.5.0): 4.7's renamed ones (MAV_SYSID, "
                        "MAVn_*) are absent, as on a 4.5 vehicle; the types are ArduCopter's; PARAM_SET as GCS_Param: "
                        "a NaN, an infinity or an unknown name ignored without a reply (as a read of an unknown "
                        "name), a finite value stored as sent, an integer truncated and clamped to its type "
                        "(ArduCopter SITL aborts on an INT32 set beyond its type: here it is clamped)",
                   ("PARAM_REQUEST_LIST", "PARAM_REQUEST_READ", "PARAM_SET")),
    "Missions, fences, rally": (YES, "uploads stored whole when complete (ArduPilot writes item by item)",
                                ("MISSION_COUNT", "MISSION_WRITE_PARTIAL_LIST", "MISSION_ITEM", "MISSION_ITEM_INT", "MISSION_REQUEST",
                                 "MISSION_REQUEST_INT", "MISSION_REQUEST_LIST", "MISSION_ACK",
                                 "MISSION_CLEAR_ALL", "MISSION_SET_CURRENT")),
    "Legacy fence and rally points": (YES, "over FENCE_TOTAL and RALLY_TOTAL, which follow the mission protocol's "
                                           "uploads; ArduCopter SITL's texts and its 'deprecated' notice; a rally point "
                                           "added by raising RALLY_TOTAL reads as never written (ArduPilot's storage "
                                           "would give back the bytes of one removed before)",
                                      ("FENCE_POINT", "FENCE_FETCH_POINT", "RALLY_POINT", "RALLY_FETCH_POINT")),
    "Offboard setpoints": (YES, "", ("SET_POSITION_TARGET_LOCAL_NED", "SET_POSITION_TARGET_GLOBAL_INT",
                                     "SET_ATTITUDE_TARGET")),
    "RC input": (YES, "simulated receiver (SIM_RC_FAIL) plus overrides", ("RC_CHANNELS_OVERRIDE",
                                                                          "MANUAL_CONTROL")),
    "Stream rates": (YES, "", ("REQUEST_DATA_STREAM",)),
    "Time sync": (YES, "", ("TIMESYNC",)),
    "Signing": (YES, "", ("SETUP_SIGNING",)),
    "MAVLink FTP": (PARTIAL, "@PARAM/param.pck (no defaults) and @MISSION/mission.dat, fence.dat, rally.dat, read-only "
                                 "(uploads by FTP refused); `list /` as ArduCopter SITL's (., .., terrain, @ROMFS, "
                                 "@SYS), those folders empty: no @SYS files, no log files by FTP (LOG_REQUEST_* "
                                 "serves them)",
                    ("FILE_TRANSFER_PROTOCOL",)),
    "Log download": (YES, "DataFlash .BIN logs (logs/NNNNNNNN.BIN) with ArduCopter's common records; no EKF, PID or "
                     "vibration records", ("LOG_REQUEST_LIST", "LOG_REQUEST_DATA", "LOG_ERASE", "LOG_REQUEST_END")),
    "Follow target": (YES, "the lead's own position reports, for FOLLOW", ("GLOBAL_POSITION_INT", "FOLLOW_TARGET")),
    "Terrain": (PARTIAL, "flat terrain at the origin's altitude; TERRAIN_REPORT in EXTRA3", ("TERRAIN_CHECK",)),
}

#: the simulated vehicle and the firmware's reactions to it -> (status, what differs)
VEHICLE = {
    "Sensors (SIM_*)": (PARTIAL, "one IMU, barometer, compass and GPS with ArduPilot SITL's models and SIM_* names "
                                 "(noise, bias, drift, vibration, lag, rate, glitch, loss, lock time); no second or "
                                 "third instance, no rangefinder, airspeed or optical flow; the barometer's airflow error "
                                 "(SIM_BARO_WCF_*), glitch, freeze and loss as AP_Baro_SITL's, no ground effect (nor "
                                 "has ArduPilot SITL's barometer); "
                                 "the compass at 100 Hz as AP_Compass_SITL, the barometer every loop period "
                                 "(AP_Baro_SITL's: 100 Hz)"),
    "EKF3": (PARTIAL, "a smaller navigation filter with EKF3's EK3_* noises and gates: per horizontal axis a Kalman "
                      "covariance of position, velocity, tilt and gyro bias (EKF3's states for them, its process noises "
                      'EK3_ACC_P_NSE, EK3_GYRO_P_NSE, EK3_GBIAS_P_NSE at its 12.5 ms step; no coupling of the axes through '
                      'the heading, which the compass alone corrects), an output observer (EK3_TAU_OUTPUT), lag '
                      'compensation, 7 s retry and glitch reset, 15 s aiding timeout, status flags, variances and messages;'
                      " no lanes, no GSF yaw, no wind or magnetic-field states; AHRS_EKF_TYPE 10 flies on the simulator's "
                      "state. EKF3's 10 s of GPS checks before it uses the GPS are SIM_EKF_DELAY (0 by default: a departure"
                      " that lets tests arm at once). On ArduPilot SITL's sensors it hovers as EKF3 does (GUIDED at 10 m, "
                      "10 s after reaching it, over MAVLink, five runs each: north sigma of SIMSTATE 5.3 mm (4.1-6.3), of "
                      "LOCAL_POSITION_NED 1.6 mm (1.1-2.1), 3.9 distinct fixes in 100 GPS_RAW_INT; ArduCopter SITL side "
                      "by side 5.4 mm (4.3-6.4), 2.0 mm (1.6-2.7), 5.2) and lags the gyros' drift as EKF3 does (the "
                      "estimated velocity ~1.5 cm/s off in a hover; ArduCopter's 1.3-1.8 cm/s); east it moves less "
                      "(SIMSTATE 5.5 mm against 8.9, LOCAL_POSITION_NED 1.7 mm against 3.4): ArduCopter's east wanders "
                      "more than its north, this one's as its north. A GPS1_DELAY_MS well above the receiver's lag misleads its"
                      ' tilt in manoeuvres (150 ms over it, five minutes of 20 m legs: a 4 deg tilt error, the hover '
                      'unharmed)'),
    "EKF failsafe": (YES, "FS_EKF_ACTION, FS_EKF_THRESH, 'EKF variance', 'EKF Failsafe: changed to LAND Mode', LAND "
                          "without a position (level); no landing pause"),
    "Crash check": (YES, "FS_CRASH_CHECK; a touchdown faster than 5 m/s or tilted past 60 deg leaves the simulated "
                         "vehicle on its side"),
    "Land detector": (PARTIAL, "thrust at its lower limit, the vehicle still, no lean asked of over 15 deg and the "
                               "thrust within 30 deg of its target for 1 s (land_detector.cpp); no 1 Hz acceleration "
                               "filter, no weight-on-wheels or rangefinder"),
    "GPS pre-arm checks": (YES, "'GPS 1: Bad fix', 'High GPS HDOP' (GPS_HDOP_GOOD), 'Need Position Estimate', the "
                                "EKF variances, 'Check mag field', 'Barometer not healthy' (no sample for 500 ms, "
                                "also SYS_STATUS's pressure bit)"),
    "Battery": (PARTIAL, "SIM_BATT_VOLTAGE, SIM_BATT_CAP_AH; the rotors' top speed follows the voltage; the "
                         "monitor measures voltage and current; SIM_BATT_RESIST, SIM_BATT_EFF and SIM_BATT_IDLE_W "
                         "are this emulator's; no MOT_BAT_VOLT_* compensation"),
    "Motor failure": (YES, "SIM_ENGINE_FAIL, SIM_ENGINE_MUL"),
}


def _name(prefix: str, number: int) -> str:
    for key, value in vars(mavlink).items():
        if key.startswith(prefix) and value == number and not key.endswith("_ENUM_END"):
            return key[len(prefix):]
    return str(number)


def problems() -> list[str]:
    """Rows that disagree with the code."""
    out = []
    fw = Firmware()
    have_modes = {m.name for m in fw.modes.values()}
    for name in ARDUCOPTER_MODES.values():
        if name not in MODES:
            out.append(f"mode {name}: no row")
    for name, (status, _) in MODES.items():
        if (status != NO) != (name in have_modes):
            out.append(f"mode {name}: row says {status}, the firmware {'has' if name in have_modes else 'lacks'} it")
    handled = {_name("MAV_CMD_", c) for c in COMMANDS}
    for name in handled - set(COMMAND_ROWS):
        out.append(f"command {name}: handled, no row")
    for name, (status, _) in COMMAND_ROWS.items():
        if (status != NO) != (name in handled):
            out.append(f"command {name}: row says {status}, the handlers {'have' if name in handled else 'lack'} it")
    accepted = {_name("MAV_CMD_", c) for c in mission.NAV_COMMANDS | mission.DO_COMMANDS | mission.CONDITION_COMMANDS}
    for name in accepted - set(MISSION_ROWS):
        out.append(f"mission item {name}: accepted, no row")
    for name, (status, _) in MISSION_ROWS.items():
        if (status != NO) != (name in accepted):
            out.append(f"mission item {name}: row says {status}, uploads {'take' if name in accepted else 'refuse'} it")
    listed = {m for _, _, msgs in SERVICES.values() for m in msgs}
    for name in set(gcs.HANDLERS) - listed:
        out.append(f"message {name}: handled, in no microservice row")
    for name in listed - set(gcs.HANDLERS):
        out.append(f"message {name}: listed, not handled")
    return out


def table() -> str:
    lines = ["| Kind | ArduCopter | Here | What differs |", "|---|---|---|---|"]
    for name, (status, note) in MODES.items():
        number = next(n for n, m in ARDUCOPTER_MODES.items() if m == name)
        lines.append(f"| mode | {name} ({number}) | {status} | {note} |")
    for name, (status, note) in COMMAND_ROWS.items():
        lines.append(f"| command | MAV_CMD_{name} | {status} | {note} |")
    for name, (status, note) in MISSION_ROWS.items():
        lines.append(f"| mission item | MAV_CMD_{name} | {status} | {note} |")
    for name, (status, note, msgs) in SERVICES.items():
        what = ", ".join(msgs) if msgs else ""
        lines.append(f"| microservice | {name}{f' ({what})' if what else ''} | {status} | {note} |")
    for name, (status, note) in VEHICLE.items():
        lines.append(f"| vehicle | {name} | {status} | {note} |")
    for _stream_id, (suffix, msgs) in streams.STREAM_GROUPS.items():
        lines.append(f"| stream | SRn_{suffix} | {YES if msgs else NO} | {', '.join(msgs) or 'no messages'} |")
    return "\n".join(lines)


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--check", action="store_true", help="only check: README.md up to date, rows true of the code")
    args = ap.parse_args(argv)
    wrong = problems()
    for line in wrong:
        print(f"compatibility table: {line}", file=sys.stderr)
    stale = write_or_check(BEGIN, END, table(), args.check, "compatibility table", "compat_doc.py")
    return 1 if wrong or stale else 0


if __name__ == "__main__":
    sys.exit(main())
