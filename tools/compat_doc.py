#!/usr/bin/env python3
"""Generate the ArduCopter compatibility page of the documentation site, and check it against the code.

    python tools/compat_doc.py           # rewrite docs/compatibility.md (and README.md's rows that differ)
    python tools/compat_doc.py --check   # exit 1 if the page is out of date or a row disagrees with the code

Every row says what ArduCopter does and how far the emulator follows it: ✓ (as ArduCopter), partial (what
differs is said), ✗ (refused: the ACK or STATUSTEXT ArduCopter gives for something it lacks).  The check
(:func:`problems`) holds each cell it can against the firmware's behaviour, not against its tables:

- every mode ArduCopter numbers has a row; a ✓ or partial mode is entered (DO_SET_MODE ACCEPTED) from
  GUIDED disarmed on the ground or from GUIDED flying at 10 m (AUTOTUNE and FLIP from ALT_HOLD with the
  throttle up), with a mission holding a DO_LAND_START, FOLL_ENABLE for FOLLOW and SID_AXIS for SYSTEMID;
  a row saying "refused (...)" or ✗ is refused, both times, with the quoted text;
- a ✓ or partial command row is taken by a handler (its COMMAND_LONG is not answered UNSUPPORTED), a ✗ row
  is answered as its note says (UNSUPPORTED);
- every command ArduCopter's ``ModeAuto::start_command`` runs has a mission-item row, and each mission row
  is held against an upload of that item: ✓ and partial accepted, ✗ refused with the MAV_MISSION_RESULT
  its note names;
- the messages a microservice row lists are the ones the link layer handles, and the stream rows are the
  firmware's stream groups (generated);
- a parameter a note names (``FS_CRASH_CHECK``, ``SIM_ENGINE_FAIL``) exists, and one it says is missing
  ("no ACRO_OPTIONS") does not; a mode's aux-switch function is generated from the RC aux table.
"""

from __future__ import annotations

import argparse
import re
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from pymavlink.dialects.v20 import ardupilotmega as mavlink  # noqa: E402
from readme_section import write_or_check  # noqa: E402

from autopilot import mission  # noqa: E402
from autopilot.firmware import Firmware  # noqa: E402
from autopilot.hal import Link  # noqa: E402
from autopilot.mavlink import gcs, streams  # noqa: E402
from autopilot.mavlink.commands import COMMANDS  # noqa: E402
from autopilot.modes.numbers import ARDUCOPTER_MODES  # noqa: E402
from autopilot.params import ParameterRegistry  # noqa: E402
from autopilot.rc_aux import MODE_FUNCTIONS  # noqa: E402

PAGE = ROOT / "docs" / "compatibility.md"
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
    "FLIP": (PARTIAL, "roll flips; pitch flips refused: the Euler model is singular at 90 deg pitch"),
    "AUTOTUNE": (PARTIAL, "ArduPilot master's AC_AutoTune_Multi twitch tests (AUTOTUNE_AXES roll, pitch, Yaw(E), "
                          "Yaw(D); _AGGR, _MIN_D, _GMBK), ATUN/ATDE logged, saved on disarm in the mode; Yaw(E)'s "
                          "Rate D steps skipped (no ATC_RAT_YAW_FLTE to tune); tested at 100 Hz; no "
                          "AUTOTUNE_TEST_GAINS switch"),
    "POSHOLD": (YES, ""),
    "BRAKE": (YES, ""),
    "THROW": (YES, "throw detection, uprighting, height and position hold, THROW_NEXTMODE, THROW_MOT_START, "
                   "THROW_TYPE, THRO logged; SIM_SHOVE_* throws the simulated vehicle"),
    "AVOID_ADSB": (YES, "AP_Avoidance's climb or descend, move horizontally and move perpendicularly (AVD_F_ACTION "
                        "2-4) at the waypoint speeds, flown on GUIDED's velocity controller; entered from a ground "
                        "station it holds (GUIDED targets refused)"),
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

#: the commands ArduCopter's ModeAuto::start_command runs (ArduCopter/mode_auto.cpp, master 00132531: each
#: ``case MAV_CMD_...``); AP_Mission itself runs DO_JUMP and the common DO items (servos, relays, ...)
START_COMMAND = (
    "NAV_VTOL_TAKEOFF", "NAV_TAKEOFF", "NAV_WAYPOINT", "NAV_VTOL_LAND", "NAV_LAND", "NAV_LOITER_UNLIM",
    "NAV_LOITER_TURNS", "NAV_LOITER_TIME", "NAV_LOITER_TO_ALT", "NAV_RETURN_TO_LAUNCH", "NAV_SPLINE_WAYPOINT",
    "NAV_GUIDED_ENABLE", "NAV_DELAY", "NAV_PAYLOAD_PLACE", "NAV_SCRIPT_TIME", "NAV_ATTITUDE_TIME",
    "CONDITION_DELAY", "CONDITION_DISTANCE", "CONDITION_YAW", "DO_CHANGE_SPEED", "DO_SET_HOME",
    "DO_SET_ROI_LOCATION", "DO_SET_ROI_NONE", "DO_SET_ROI", "DO_MOUNT_CONTROL", "DO_GUIDED_LIMITS", "DO_WINCH",
    "DO_RETURN_PATH_START", "DO_LAND_START",
)

#: mission item name -> (status, what differs); held against an upload of the item
MISSION_ROWS = {
    "NAV_WAYPOINT": (YES, "hold time, acceptance radius; altitude 0 keeps the current altitude"),
    "NAV_SPLINE_WAYPOINT": (PARTIAL, "flown as a straight waypoint"),
    "NAV_TAKEOFF": (YES, ""),
    "NAV_VTOL_TAKEOFF": (NO, "MAV_MISSION_UNSUPPORTED: not built here (ArduCopter flies it as NAV_TAKEOFF: stricter)"),
    "NAV_LAND": (YES, ""),
    "NAV_VTOL_LAND": (NO, "MAV_MISSION_UNSUPPORTED: not built here (ArduCopter flies it as NAV_LAND: stricter)"),
    "NAV_RETURN_TO_LAUNCH": (YES, ""),
    "NAV_LOITER_TIME": (YES, ""),
    "NAV_LOITER_TURNS": (YES, ""),
    "NAV_LOITER_UNLIM": (YES, ""),
    "NAV_LOITER_TO_ALT": (NO, "MAV_MISSION_UNSUPPORTED: not built here (ArduCopter SITL takes and runs it: stricter)"),
    "NAV_GUIDED_ENABLE": (NO, "MAV_MISSION_UNSUPPORTED: not built here (ArduCopter SITL takes it and hands control to GUIDED targets: stricter)"),
    "NAV_SCRIPT_TIME": (NO, "MAV_MISSION_UNSUPPORTED: no Lua scripting (ArduCopter SITL takes it in an upload: stricter)"),
    "NAV_ATTITUDE_TIME": (NO, "MAV_MISSION_UNSUPPORTED: not built here (ArduCopter SITL takes and runs it: stricter)"),
    "DO_JUMP": (YES, ""),
    "DO_CHANGE_SPEED": (YES, ""),
    "DO_SET_HOME": (YES, ""),
    "DO_SET_SERVO": (YES, ""),
    "DO_SET_RELAY": (YES, ""),
    "DO_SET_ROI_LOCATION": (YES, ""),
    "DO_SET_ROI": (YES, ""),
    "DO_SET_ROI_NONE": (YES, ""),
    "DO_MOUNT_CONTROL": (YES, "accepted and run; no mount is simulated (as ArduCopter SITL's default set-up), so "
                              "nothing moves"),
    "DO_WINCH": (YES, "accepted and run; no winch is simulated (as ArduCopter SITL's default set-up), so nothing "
                      "moves"),
    "DO_GUIDED_LIMITS": (PARTIAL, "accepted, no effect: its limits bound a NAV_GUIDED_ENABLE, which is refused here"),
    "CONDITION_DELAY": (YES, ""),
    "CONDITION_YAW": (YES, ""),
    "CONDITION_DISTANCE": (NO, "MAV_MISSION_UNSUPPORTED: not built here (ArduCopter SITL takes and runs it: stricter)"),
    "NAV_DELAY": (NO, "MAV_MISSION_UNSUPPORTED: not built here (ArduCopter SITL takes and runs it: stricter)"),
    "NAV_PAYLOAD_PLACE": (NO, "MAV_MISSION_UNSUPPORTED: not built here (ArduCopter SITL takes and runs it: stricter)"),
    "DO_LAND_START": (YES, "marks a landing sequence for AUTO_RTL"),
    "DO_RETURN_PATH_START": (PARTIAL, "a marker, as ArduCopter's; AUTO_RTL starts from a DO_LAND_START only"),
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
    "Parameters": (PARTIAL, "4.5's names, as the version the vehicle reports (4.5.0): 4.7's renamed ones (MAV_SYSID, "
                        "MAVn_*) are absent, as on a 4.5 vehicle; the types are ArduCopter's; PARAM_SET as GCS_Param: "
                        "a NaN, an infinity or an unknown name ignored without a reply (as a read of an unknown "
                        "name), a finite value stored as sent, an integer truncated and clamped to its type "
                        "(ArduCopter SITL aborts on an INT32 set beyond its type: here it is clamped); a group "
                        "ArduPilot lists only once its switch is on (ADSB_* after ADSB_TYPE, AVD_* after AVD_ENABLE, "
                        "FOLL_* after FOLL_ENABLE: the list grows, param_count with it) is listed always",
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
    "ADS-B traffic": (PARTIAL, "AP_ADSB's list (ADSB_TYPE, ADSB_LIST_MAX, ADSB_LIST_RADIUS, ADSB_LIST_ALT, "
                               "ADSB_ICAO_ID) from ADSB_VEHICLE on any link and, in a swarm, the other vehicles' ADS-B "
                               "out; AP_Avoidance (AVD_*) with ArduCopter's actions and recovery, COLLISION once a "
                               "second to every link, as ArduCopter SITL; its vertical approach is the separation "
                               "now, as that binary reports it; no ADS-B out (the transceiver's settings), no "
                               "ADSB_VEHICLE stream (SRn_ADSB), no ADSB log records, no GLOBAL_POSITION_INT avoidance "
                               "source (DEV_OPTIONS)",
                      ("ADSB_VEHICLE",)),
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


class _Probe:
    """A fresh vehicle in lockstep and a socket-free ground station (system 255) on one of its links."""

    def __init__(self, flying: bool = False, params: dict | None = None) -> None:
        from sitl.app.harness import Harness
        self.h = Harness()
        self.fw = self.h.firmware
        for name, value in (params or {}).items():
            self.fw.params.set(name, value)
        self.link = Link("compat")
        self.fw.gcs.add_link(self.link)
        self.mav = mavlink.MAVLink(None, srcSystem=255, srcComponent=190)
        self.parser = mavlink.MAVLink(None)
        self.received: list = []
        self.h.run_for(0.1)
        self.fw.set_mode(4)
        start, land = _mission_item(1, mavlink.MAV_CMD_NAV_TAKEOFF, alt=10.0), _mission_item(3, mavlink.MAV_CMD_NAV_LAND)
        self.fw.missions.replace(mission.MISSION, [_mission_item(0, mavlink.MAV_CMD_NAV_WAYPOINT), start,
                                                  _mission_item(2, mavlink.MAV_CMD_DO_LAND_START), land])
        if flying:
            self.fw.arm()
            self.fw.takeoff(10.0)
            self.h.run_for(8.0)

    def send(self, msg) -> list:
        """``msg`` delivered, a tenth of a second flown; the messages the vehicle sent meanwhile."""
        self.link.deliver(msg.pack(self.mav))
        new: list = []
        for _ in range(40):
            self.h.step()
            for data in self.link.drain():
                new.extend(self.parser.parse_buffer(data) or [])
        self.received.extend(new)
        return new

    def command(self, command: int, *params: float) -> tuple[int | None, str]:
        """The COMMAND_ACK's result for a COMMAND_LONG, and the last STATUSTEXT sent with it."""
        p = (list(params) + [0.0] * 7)[:7]
        got = self.send(mavlink.MAVLink_command_long_message(1, 1, command, 0, *p))
        acks = [m.result for m in got if m.get_type() == "COMMAND_ACK" and m.command == command]
        texts = [m.text for m in got if m.get_type() == "STATUSTEXT"]
        return (acks[0] if acks else None), (texts[-1] if texts else "")


def _mission_item(seq: int, command: int, alt: float = 0.0) -> mission.MissionItem:
    return mission.MissionItem(seq, mavlink.MAV_FRAME_GLOBAL_RELATIVE_ALT_INT, command, 0, 1, 0.0, 0.0, 0.0, 0.0,
                               -353632610, 1491652300, alt)


def _mode_problems() -> list[str]:
    out = []
    have = {m.name for m in Firmware().modes.values()}
    for name in ARDUCOPTER_MODES.values():
        if name not in MODES:
            out.append(f"mode {name}: no row")
    for name, (status, _) in MODES.items():
        if (status != NO) != (name in have):
            out.append(f"mode {name}: row says {status}, the firmware {'has' if name in have else 'lacks'} it")
    # behaviour: each mode entered, or refused as written
    set_mode = mavlink.MAV_CMD_DO_SET_MODE
    needs = {"FOLLOW": {"FOLL_ENABLE": 1}, "SYSTEMID": {"SID_AXIS": 1}}
    for name, (status, note) in MODES.items():
        number = next(n for n, m in ARDUCOPTER_MODES.items() if m == name)
        refused = re.match(r"refused \('([^']+)'\)", note)
        quoted = re.match(r'"([^"]+)"', note)
        tries = []
        for flying in (False, True):
            probe = _Probe(flying, needs.get(name))
            if flying and name in ("FLIP", "AUTOTUNE"):        # (from a stick mode, the throttle up)
                probe.send(mavlink.MAVLink_rc_channels_override_message(1, 1, 1500, 1500, 1500, 1500, 0, 0, 0, 0))
                probe.command(set_mode, 1, 2)
            tries.append(probe.command(set_mode, 1, number))
        entered = any(result == mavlink.MAV_RESULT_ACCEPTED for result, _ in tries)
        if status == NO or refused:
            match = refused or quoted
            said = match.group(1) if match is not None else None
            if entered:
                out.append(f"mode {name}: row says refused, DO_SET_MODE entered it")
            elif said is not None and not all(said in text for _, text in tries):
                out.append(f"mode {name}: row says {said!r}, the vehicle said {tries[0][1]!r}")
        elif not entered:
            out.append(f"mode {name}: row says {status}, DO_SET_MODE refused it ({tries[-1][1]!r})")
    return out


#: a command's parameters for the probe where zeros would not be a request ArduCopter takes
PROBE_PARAMS = {"DO_SET_MODE": (1, 4)}


def _command_problems() -> list[str]:
    out = []
    handled = {_name("MAV_CMD_", c) for c in COMMANDS}
    for name in handled - set(COMMAND_ROWS):
        out.append(f"command {name}: handled, no row")
    probe = _Probe()
    for name, (status, note) in COMMAND_ROWS.items():
        if (status != NO) != (name in handled):
            out.append(f"command {name}: row says {status}, the handlers {'have' if name in handled else 'lack'} it")
        number = getattr(mavlink, f"MAV_CMD_{name}", None)
        if number is None or name in ("PREFLIGHT_REBOOT_SHUTDOWN", "DO_FLIGHTTERMINATION"):
            continue                      # (not in pymavlink's dialect; or zero parameters that would end the probe)
        if name == "DO_REPOSITION":                         # (COMMAND_INT only, as ArduPilot)
            got = probe.send(mavlink.MAVLink_command_int_message(
                1, 1, mavlink.MAV_FRAME_GLOBAL_RELATIVE_ALT_INT, number, 0, 0, -1, 0, 0, 0, -353632610, 1491652300,
                10.0))
            result = next((m.result for m in got if m.get_type() == "COMMAND_ACK"), None)
        else:
            result, _ = probe.command(number, *PROBE_PARAMS.get(name, ()))
        unsupported = result == mavlink.MAV_RESULT_UNSUPPORTED
        if result is None:
            out.append(f"command {name}: no COMMAND_ACK")
        elif status == NO and not (unsupported and note.startswith("UNSUPPORTED")):
            out.append(f"command {name}: row says {note!r}, the vehicle answered {result}")
        elif status != NO and unsupported:
            out.append(f"command {name}: row says {status}, the vehicle answered UNSUPPORTED")
    return out


def _mission_problems() -> list[str]:
    out = [f"mission item {name}: ModeAuto::start_command runs it, no row" for name in START_COMMAND
           if name not in MISSION_ROWS]
    for name, (status, note) in MISSION_ROWS.items():
        command = getattr(mavlink, f"MAV_CMD_{name}")
        positional = name.startswith("NAV_") and name != "NAV_RETURN_TO_LAUNCH"
        item = mission.MissionItem(1, mavlink.MAV_FRAME_GLOBAL_RELATIVE_ALT_INT, command, 0, 1, 1.0, 0.0, 0.0, 0.0,
                                   -353632610 if positional else 0, 1491652300 if positional else 0, 10.0)
        result = mission.validate(item, 2)
        said = mavlink.enums["MAV_MISSION_RESULT"][result].name
        if status == NO and not note.startswith(said if result != mavlink.MAV_MISSION_ACCEPTED else "\0"):
            out.append(f"mission item {name}: row says {note!r}, an upload gets {said}")
        elif status != NO and result != mavlink.MAV_MISSION_ACCEPTED:
            out.append(f"mission item {name}: row says {status}, an upload gets {said}")
    accepted = {_name("MAV_CMD_", c) for c in mission.NAV_COMMANDS | mission.DO_COMMANDS | mission.CONDITION_COMMANDS}
    for name in accepted - set(MISSION_ROWS):
        out.append(f"mission item {name}: accepted, no row")
    return out


#: upper-case words of the notes that are not parameters (messages, commands, results, ...)
_NOT_PARAMS = re.compile(r"^(MAV_|MAVn_|MISSION_|NAV_|DO_|CONDITION_|COMMAND_|GLOBAL_|LOCAL_|SET_|FILE_|LOG_|"
                         r"RC_CHANNELS|FOLLOW_TARGET|TERRAIN_|GPS_RAW|ATTITUDE_|SYS_STATUS|PARAM_|FENCE_TOTAL|"
                         r"RALLY_TOTAL|EXTENDED_|POWER_|NAV_CONTROLLER|POSITION_TARGET|SERVO_OUTPUT|RAW_IMU|"
                         r"SCALED_|SYSTEM_TIME|BATTERY_STATUS|EKF_STATUS|HOME_POSITION|VFR_HUD|AHRS|SIMSTATE|"
                         r"LOCAL_POSITION|TEMPORARILY_REJECTED|UNSUPPORTED|HELI_|AP_|AC_|AUTO_RTL|SMART_RTL|"
                         r"ALT_HOLD|GUIDED_NOGPS|AVOID_ADSB|MANUAL_CONTROL|LOITER_|RTL_|EK3_TAU_OUTPUT$|ADSB_VEHICLE|ADS-B|"
                         r"SRn_ADSB|DEV_OPTIONS)")


#: ArduPilot's parameters a note names as ArduPilot's own (what ArduCopter SITL's default is), not as ours
ARDUPILOT_ONLY = {"SERVO_DSHOT_ESC"}


def _note_parameter_problems() -> list[str]:
    """A parameter named in a note exists; one the note says is missing ("no X") does not.  A name ending
    in ``*`` or ``n`` stands for a family (LOIT_BRK_*, SRn_*): it is held by its prefix."""
    names = ParameterRegistry.from_defaults().names()
    out = []
    rows = [("mode", k, v[1]) for k, v in MODES.items()] + [("command", k, v[1]) for k, v in COMMAND_ROWS.items()] \
        + [("mission item", k, v[1]) for k, v in MISSION_ROWS.items()] \
        + [("microservice", k, v[1]) for k, v in SERVICES.items()] + [("vehicle", k, v[1]) for k, v in VEHICLE.items()]
    for kind, row, note in rows:
        for m in re.finditer(r"(\bno (?:[a-z]+ )?)?(\b[A-Z][A-Z0-9]*(?:_[A-Z0-9]+)+)(?![a-z])(_\*)?", note):
            word, family = m.group(2), m.group(3) is not None
            if word in ARDUPILOT_ONLY or _NOT_PARAMS.match(word) and not word.startswith(("EK3_", "LOIT_")):
                continue
            present = any(n.startswith(word + "_") for n in names) if family else word in names
            if m.group(1) and present:
                out.append(f"{kind} {row}: the note says no {word}, the registry has it")
            elif not m.group(1) and not present:
                out.append(f"{kind} {row}: the note names {word}, which is not a parameter")
    return out


def problems() -> list[str]:
    """Rows that disagree with the code or with the vehicle's behaviour."""
    out = _mode_problems() + _command_problems() + _mission_problems() + _note_parameter_problems()
    listed = {m for _, _, msgs in SERVICES.values() for m in msgs}
    for name in set(gcs.HANDLERS) - listed:
        out.append(f"message {name}: handled, in no microservice row")
    for name in listed - set(gcs.HANDLERS):
        out.append(f"message {name}: listed, not handled")
    return out


def table(differences_only: bool = False) -> str:
    """The compatibility table; ``differences_only``: its partial and ✗ rows (the README's)."""
    lines = ["| Kind | ArduCopter | Here | What differs |", "|---|---|---|---|"]
    for name, (status, note) in MODES.items():
        number = next(n for n, m in ARDUCOPTER_MODES.items() if m == name)
        aux = [f for f, mode in MODE_FUNCTIONS.items() if mode == number]
        switch = f"aux switch: RCn_OPTION {aux[0]}" if aux else ""
        lines.append(f"| mode | {name} ({number}) | {status} | {'; '.join(t for t in (note, switch) if t)} |")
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
    if differences_only:
        lines = lines[:2] + [line for line in lines[2:] if f"| {YES} |" not in line]
    return "\n".join(lines)


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--check", action="store_true", help="only check: the page up to date, rows true of the code")
    args = ap.parse_args(argv)
    wrong = problems()
    for line in wrong:
        print(f"compatibility table: {line}", file=sys.stderr)
    stale = max(write_or_check(PAGE, BEGIN, END, table(), args.check, "compatibility table", "compat_doc.py"),
                write_or_check(ROOT / "README.md", BEGIN, END, table(differences_only=True), args.check,
                               "table of what differs from ArduCopter", "compat_doc.py"))
    return 1 if wrong or stale else 0


if __name__ == "__main__":
    sys.exit(main())
