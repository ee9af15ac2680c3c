"""Command microservice: COMMAND_LONG and COMMAND_INT, each answered by exactly one
COMMAND_ACK addressed to the requester, and the SET_MODE message.

A retransmission (``confirmation`` > 0) of a command this sender had executed
in the last few seconds is acknowledged again with the stored result, not
executed twice.  Unknown commands get UNSUPPORTED; a mode change, takeoff,
land, RTL or mission start the vehicle refuses gets FAILED, as ArduCopter
answers them; other commands invalid in the current state DENIED; each
refusal comes with a STATUSTEXT saying why.
"""

from __future__ import annotations

import math

from autopilot.fence import ALT_MIN
from autopilot.geo import Location, global_to_ned
from autopilot.mavlink import telemetry
from autopilot.mavlink.codec import (
    MAV_RESULT_ACCEPTED,
    MAV_RESULT_DENIED,
    MAV_RESULT_FAILED,
    MAV_RESULT_TEMPORARILY_REJECTED,
    MAV_RESULT_UNSUPPORTED,
    Message,
    Sender,
    mavlink,
)
from autopilot.mavlink.command_args import MAX_HOME_DISTANCE, Command, location_ned
from autopilot.mavlink.context import Context
from autopilot.mavlink.missions import set_current
from autopilot.mission import MISSION
from autopilot.modes.numbers import ModeNumber, ModeReason
from autopilot.navigation import SPEED_KINDS
from autopilot.severity import SEV_CRITICAL, SEV_INFO, SEV_WARNING
from autopilot.version import banner

FORCE_ARM = (2989, 21196)        # MAVProxy's "arm throttle force", MAVSDK's kill/force
FORCE_DISARM = 21196
RETRY_WINDOW_US = 5_000_000
MAX_REMEMBERED = 64              # (sender, command) results kept for retries; the oldest go first


class ExecutedCommands(dict[tuple[Sender, int], tuple[int, int]]):
    """(sender, command) -> (time_us, result) of the commands executed lately, for the retries of them
    (bounded: :data:`MAX_REMEMBERED`); the command microservice's state, kept for all channels."""


def _ack(ctx: Context, cmd: Command, result: int) -> Message:
    return mavlink.MAVLink_command_ack_message(cmd.command, result, 0, 0, cmd.sender[0], cmd.sender[1])


def _refuse(ctx: Context, why: str, result: int = MAV_RESULT_DENIED) -> int:
    ctx.fw.statustext(SEV_WARNING, why)
    return result


# ArduCopter answers a mode change, takeoff, land, RTL or mission start that the vehicle refuses -- booting
# or not -- with MAV_RESULT_FAILED (GCS_Common's _set_mode_common, GCS_MAVLINK_Copter's handlers)
REFUSED = MAV_RESULT_FAILED


# --- the commands ---------------------------------------------------------------------

def cmd_component_arm_disarm(ctx: Context, cmd: Command, out: list[Message]) -> int:
    fw = ctx.fw
    if cmd.p1 == 1.0:
        if not fw.ekf_ready and cmd.p2 not in FORCE_ARM:
            fw.statustext(SEV_CRITICAL, "PreArm: EKF still initialising")
            return MAV_RESULT_FAILED                      # a pre-arm failure, as AP_Arming's
        ok, _why = fw.arm(force=cmd.p2 in FORCE_ARM)
        return MAV_RESULT_ACCEPTED if ok else MAV_RESULT_FAILED
    if cmd.p1 == 0.0:
        ok, _why = fw.disarm(force=cmd.p2 == FORCE_DISARM)
        return MAV_RESULT_ACCEPTED if ok else MAV_RESULT_DENIED
    return _refuse(ctx, f"Arm/disarm: param1 must be 0 or 1, got {cmd.p1:g}", MAV_RESULT_FAILED)


def _set_mode_common(ctx: Context, base: float, custom: float) -> int:
    if not (math.isfinite(base) and math.isfinite(custom)):
        return _refuse(ctx, "Set mode: non-finite parameters", MAV_RESULT_FAILED)
    if not int(base) & mavlink.MAV_MODE_FLAG_CUSTOM_MODE_ENABLED:
        return _refuse(ctx, "Set mode: only custom modes (base_mode bit 1) are supported", MAV_RESULT_UNSUPPORTED)
    ok, _why = ctx.fw.set_mode(int(custom), ModeReason.GCS_COMMAND)
    return MAV_RESULT_ACCEPTED if ok else REFUSED


def cmd_do_set_mode(ctx: Context, cmd: Command, out: list[Message]) -> int:
    # p1's SAFETY_ARMED bit (copied by some clients) is not an arming request: only bit 1 is read
    return _set_mode_common(ctx, cmd.p1, cmd.p2)


def cmd_nav_takeoff(ctx: Context, cmd: Command, out: list[Message]) -> int:
    alt = cmd.z
    if not math.isfinite(alt) or not 0.0 < alt <= 10000.0:
        return _refuse(ctx, f"Takeoff: altitude {alt:g} m is not in 0..10000", REFUSED)
    if cmd.is_int and cmd.frame in (mavlink.MAV_FRAME_GLOBAL, mavlink.MAV_FRAME_GLOBAL_INT):
        alt = alt - ctx.fw.home.alt_amsl
    ok, _why = ctx.fw.takeoff(alt)
    return MAV_RESULT_ACCEPTED if ok else REFUSED


def cmd_nav_land(ctx: Context, cmd: Command, out: list[Message]) -> int:
    ok, _ = ctx.fw.set_mode(ModeNumber.LAND, ModeReason.GCS_COMMAND)
    return MAV_RESULT_ACCEPTED if ok else REFUSED


def cmd_nav_return_to_launch(ctx: Context, cmd: Command, out: list[Message]) -> int:
    ok, _ = ctx.fw.set_mode(ModeNumber.RTL, ModeReason.GCS_COMMAND)
    return MAV_RESULT_ACCEPTED if ok else REFUSED


def cmd_do_land_start(ctx: Context, cmd: Command, out: list[Message]) -> int:
    """Fly the mission's landing sequence: AUTO_RTL (ArduCopter's jump_to_landing_sequence_auto_RTL)."""
    ok, _ = ctx.fw.set_mode(ModeNumber.AUTO_RTL, ModeReason.GCS_COMMAND)
    return MAV_RESULT_ACCEPTED if ok else REFUSED


def cmd_do_reposition(ctx: Context, cmd: Command, out: list[Message]) -> int:
    fw = ctx.fw
    if not cmd.is_int:
        return MAV_RESULT_UNSUPPORTED                 # as ArduPilot: lat/lon need COMMAND_INT precision
    change_mode = int(cmd.p2) & mavlink.MAV_DO_REPOSITION_FLAGS_CHANGE_MODE if math.isfinite(cmd.p2) else 0
    target = location_ned(ctx, cmd)
    if isinstance(target, str):
        return _refuse(ctx, f"Reposition: {target}", MAV_RESULT_DENIED)
    if target[2] > 0.0:
        return _refuse(ctx, "Reposition: target below home", MAV_RESULT_DENIED)
    why = fw.fence_refuses(target)
    if why:
        return _refuse(ctx, f"Reposition: {why}", MAV_RESULT_FAILED)
    if not fw.mode.accepts_position_targets:
        if not change_mode:
            return _refuse(ctx, "Reposition: not in GUIDED", MAV_RESULT_DENIED)
        ok, _ = fw.set_mode(ModeNumber.GUIDED, ModeReason.GCS_COMMAND)
        if not ok:
            return REFUSED
    # ArduCopter's handle_command_int_do_reposition reads neither param1 (speed) nor param4 (yaw): the
    # vehicle yaws by WP_YAW_BEHAVIOR at WPNAV_SPEED (MAVSDK sends param4 in radians, the spec says degrees)
    fw.guided_position(target, None)
    return MAV_RESULT_ACCEPTED


def cmd_do_change_speed(ctx: Context, cmd: Command, out: list[Message]) -> int:
    speed_type, speed = cmd.p1, cmd.p2
    if not math.isfinite(speed) or speed == -1.0:
        return MAV_RESULT_ACCEPTED                     # -1: no change
    if not 0.0 < speed <= 50.0:
        return _refuse(ctx, f"Change speed: {speed:g} m/s not in 0..50", MAV_RESULT_DENIED)
    kind = SPEED_KINDS.get(int(speed_type) if math.isfinite(speed_type) else -1)
    if kind is None:
        return _refuse(ctx, f"Change speed: speed type {speed_type:g} unknown", MAV_RESULT_DENIED)
    ctx.fw.set_nav_speed(kind, speed)
    return MAV_RESULT_ACCEPTED


def cmd_condition_yaw(ctx: Context, cmd: Command, out: list[Message]) -> int:
    """As ArduCopter's handle_MAV_CMD_CONDITION_YAW: param1 0..360 and param4 0 or 1, else FAILED; accepted
    in any mode, on the ground too, and acted on by the modes that steer the yaw (GUIDED, AUTO)."""
    fw = ctx.fw
    angle, rate, direction, relative = cmd.p1, cmd.p2, cmd.p3, cmd.p4
    if not (math.isfinite(angle) and 0 <= angle <= 360 and relative in (0.0, 1.0)
            and math.isfinite(rate) and math.isfinite(direction)):
        return _refuse(ctx, "Condition yaw: angle must be 0..360 deg, param4 0 or 1", MAV_RESULT_FAILED)
    if relative:
        yaw = fw.est.yaw + (-1.0 if direction < 0 else 1.0) * math.radians(angle)
    else:
        yaw = math.radians(angle)
    fw.set_yaw_target(yaw, math.radians(rate) if rate > 0 else 0.0)
    return MAV_RESULT_ACCEPTED


def cmd_do_set_home(ctx: Context, cmd: Command, out: list[Message]) -> int:
    fw = ctx.fw
    if cmd.p1 == 1.0:
        fw.set_home(fw.location())
        return MAV_RESULT_ACCEPTED
    if cmd.is_int:
        lat, lon = cmd.x * 1e-7, cmd.y * 1e-7
    else:
        lat, lon = cmd.x, cmd.y
    try:
        loc = Location(lat, lon, cmd.z)
    except ValueError as exc:
        return _refuse(ctx, f"Set home: {exc}", MAV_RESULT_DENIED)
    n, e, _ = global_to_ned(fw.origin, lat, lon, cmd.z)
    if math.hypot(n, e) > MAX_HOME_DISTANCE:
        return _refuse(ctx, "Set home: too far from the EKF origin", MAV_RESULT_DENIED)
    fw.set_home(loc)
    return MAV_RESULT_ACCEPTED


MAX_INTERVAL_US = 65_535_000     # ArduPilot keeps intervals in uint16 milliseconds and clips longer ones


def _message_id(value: float) -> int | None:
    """A MAVLink message id from a float parameter, or None when it is not a whole number in 0..2^24-1."""
    if not math.isfinite(value) or value != int(value) or not 0 <= value < 1 << 24:
        return None
    return int(value)


def _no_message(ctx: Context, value: float) -> int:
    shown = int(value) & 0xFFFFFFFF if math.isfinite(value) else value   # as ArduPilot's (uint32_t) cast
    return _refuse(ctx, f"No ap_message for mavlink id ({shown})", MAV_RESULT_FAILED)


def cmd_set_message_interval(ctx: Context, cmd: Command, out: list[Message]) -> int:
    """ArduPilot's set_message_interval: -1 stops, 0 restores the default, < -1 is DENIED, longer than
    65535 ms is clipped; here the loop rate (400 Hz) is the fastest a message can stream."""
    msgid, interval = _message_id(cmd.p1), cmd.p2
    if msgid is None or msgid not in telemetry.BUILDERS:
        return _no_message(ctx, cmd.p1)
    if not math.isfinite(interval) or interval < -1:
        return MAV_RESULT_DENIED
    interval = -1 if interval < 0 else min(int(interval), MAX_INTERVAL_US)
    if 0 < interval < 1e6 / 400:
        interval = int(1e6 / 400)
    ctx.channel.streams.set_interval(msgid, interval, ctx.fw.time_us)
    return MAV_RESULT_ACCEPTED


def cmd_get_message_interval(ctx: Context, cmd: Command, out: list[Message]) -> int:
    """MESSAGE_INTERVAL (message_id is uint16): the interval, -1 when not streamed; an id we cannot stream
    is answered with interval 0 and FAILED, as ArduPilot."""
    msgid = _message_id(cmd.p1)
    if msgid is None or msgid > 0xFFFF:
        return _no_message(ctx, cmd.p1)
    if msgid not in telemetry.BUILDERS:
        out.append(mavlink.MAVLink_message_interval_message(msgid, 0))
        return MAV_RESULT_FAILED
    out.append(mavlink.MAVLink_message_interval_message(msgid, ctx.channel.streams.interval(msgid)))
    return MAV_RESULT_ACCEPTED


def cmd_request_message(ctx: Context, cmd: Command, out: list[Message]) -> int:
    msgid = _message_id(cmd.p1)
    builder = telemetry.BUILDERS.get(msgid) if msgid is not None else None
    if builder is None:
        return _refuse(ctx, f"Request message: {cmd.p1:g} not available", MAV_RESULT_FAILED)
    msg = builder(ctx.fw)
    if msg is None:
        return _refuse(ctx, f"Request message: {msgid} not available now", MAV_RESULT_FAILED)
    out.append(msg)
    return MAV_RESULT_ACCEPTED


def cmd_do_fence_enable(ctx: Context, cmd: Command, out: list[Message]) -> int:
    """param1: 0 disable, 1 enable, 2 disable the floor (minimum altitude) only; like ArduPilot, not saved."""
    fw = ctx.fw
    if cmd.p1 not in (0.0, 1.0, 2.0):
        return MAV_RESULT_DENIED
    if cmd.p1 == 2.0:
        fw.fence.floor_enabled = False
        fw.fence.breaches &= ~ALT_MIN
        return MAV_RESULT_ACCEPTED
    fw.params.set("FENCE_ENABLE", int(cmd.p1))
    fw.fence.floor_enabled = True
    fw.statustext(SEV_INFO, "Fence enabled" if cmd.p1 else "Fence disabled")
    return MAV_RESULT_ACCEPTED


def cmd_do_set_servo(ctx: Context, cmd: Command, out: list[Message]) -> int:
    """param1: output channel (1-based, 5-16: 1-4 are the motors), param2: PWM [us]; seen in SERVO_OUTPUT_RAW."""
    if not (math.isfinite(cmd.p1) and math.isfinite(cmd.p2)):
        return MAV_RESULT_DENIED
    why = ctx.fw.set_servo(int(cmd.p1), int(cmd.p2))
    return _refuse(ctx, f"Set servo: {why}", MAV_RESULT_FAILED) if why else MAV_RESULT_ACCEPTED


def cmd_do_set_relay(ctx: Context, cmd: Command, out: list[Message]) -> int:
    """param1: relay instance (0-based), param2: 0 off, 1 on."""
    if not (math.isfinite(cmd.p1) and cmd.p2 in (0.0, 1.0)):
        return MAV_RESULT_DENIED
    why = ctx.fw.set_relay(int(cmd.p1), cmd.p2 == 1.0)
    return _refuse(ctx, f"Set relay: {why}", MAV_RESULT_FAILED) if why else MAV_RESULT_ACCEPTED


def cmd_do_motor_test(ctx: Context, cmd: Command, out: list[Message]) -> int:
    """GCS_MAVLINK_Copter's DO_MOTOR_TEST: param1 motor (test order), param2 throttle type, param3 throttle,
    param4 timeout [s], param5 motor count (autopilot/motor_test.py)."""
    values = (cmd.p1, cmd.p2, cmd.p3, cmd.p4, cmd.x)
    if not all(math.isfinite(v) and v >= 0.0 for v in values) or cmd.p3 > 65535:
        return MAV_RESULT_FAILED
    ok = ctx.fw.motor_test_start(int(cmd.p1) & 0xFF, int(cmd.p2) & 0xFF, int(cmd.p3), cmd.p4, int(cmd.x) & 0xFF)
    return MAV_RESULT_ACCEPTED if ok else MAV_RESULT_FAILED


def cmd_run_prearm_checks(ctx: Context, cmd: Command, out: list[Message]) -> int:
    """GCS_MAVLINK::handle_command_run_prearm_checks: armed, TEMPORARILY_REJECTED; else the checks run and a
    failure is said (as arming would say it)."""
    fw = ctx.fw
    if fw.armed:
        return MAV_RESULT_TEMPORARILY_REJECTED
    why = fw.prearm_failure()
    if why is not None:
        fw.statustext(SEV_CRITICAL, why)
    return MAV_RESULT_ACCEPTED


def cmd_do_flighttermination(ctx: Context, cmd: Command, out: list[Message]) -> int:
    """GCS_MAVLINK_Copter::handle_flight_termination: param1 > 0.5 disarms at once, flying or not."""
    if not (math.isfinite(cmd.p1) and cmd.p1 > 0.5):
        return MAV_RESULT_FAILED
    ctx.fw.disarm("flight termination", force=True)
    return MAV_RESULT_ACCEPTED


def cmd_battery_reset(ctx: Context, cmd: Command, out: list[Message]) -> int:
    """AP_BattMonitor::reset_remaining_mask: param1 the battery mask (bit 0: the one battery), param2 the charge
    left [%]; the consumed charge and energy are set from it and the battery failsafe re-evaluated."""
    if not (math.isfinite(cmd.p1) and math.isfinite(cmd.p2)) or not 0 <= cmd.p1 <= 65535:
        return MAV_RESULT_FAILED
    if not int(cmd.p1) & 1:
        return MAV_RESULT_FAILED                          # no battery of the mask here
    ctx.fw.battery.reset_remaining(ctx.fw.params, cmd.p2)
    return MAV_RESULT_ACCEPTED


def cmd_do_aux_function(ctx: Context, cmd: Command, out: list[Message]) -> int:
    """param1: the aux function (RCn_OPTION numbers), param2: switch position 0 low, 1 middle, 2 high
    (GCS_MAVLINK::handle_command_do_aux_function)."""
    if not (math.isfinite(cmd.p1) and math.isfinite(cmd.p2)) or not 0 <= cmd.p2 <= 2 or not 0 <= cmd.p1 <= 65535:
        return MAV_RESULT_DENIED
    return MAV_RESULT_ACCEPTED if ctx.fw.aux_function(int(cmd.p1), int(cmd.p2)) else MAV_RESULT_FAILED


def cmd_do_repeat_servo(ctx: Context, cmd: Command, out: list[Message]) -> int:
    """param1: output (5-16), param2: PWM [us], param3: cycles, param4: cycle time [s]."""
    if not all(math.isfinite(v) for v in (cmd.p1, cmd.p2, cmd.p3, cmd.p4)) or not 0 <= cmd.p2 <= 65535:
        return MAV_RESULT_DENIED
    why = ctx.fw.repeat_servo(int(cmd.p1), int(cmd.p2), int(cmd.p3), max(0.0, cmd.p4))
    return _refuse(ctx, f"Repeat servo: {why}", MAV_RESULT_FAILED) if why else MAV_RESULT_ACCEPTED


def cmd_do_repeat_relay(ctx: Context, cmd: Command, out: list[Message]) -> int:
    """param1: relay instance (0-based), param2: cycles, param3: cycle time [s]."""
    if not all(math.isfinite(v) for v in (cmd.p1, cmd.p2, cmd.p3)):
        return MAV_RESULT_DENIED
    why = ctx.fw.repeat_relay(int(cmd.p1), int(cmd.p2), max(0.0, cmd.p3))
    return _refuse(ctx, f"Repeat relay: {why}", MAV_RESULT_FAILED) if why else MAV_RESULT_ACCEPTED


def cmd_do_set_roi_location(ctx: Context, cmd: Command, out: list[Message]) -> int:
    """Face a location (param5-7, or x/y/z of COMMAND_INT) in GUIDED and AUTO until DO_SET_ROI_NONE."""
    fw = ctx.fw
    if not fw.mode.accepts_yaw_targets:
        return _refuse(ctx, f"ROI: needs GUIDED or AUTO (in {fw.mode.name})", MAV_RESULT_DENIED)
    target = location_ned(ctx, cmd)
    if isinstance(target, str):
        return _refuse(ctx, f"ROI: {target}", MAV_RESULT_DENIED)
    fw.set_roi_target((target[0], target[1]))
    return MAV_RESULT_ACCEPTED


def cmd_do_set_roi_none(ctx: Context, cmd: Command, out: list[Message]) -> int:
    fw = ctx.fw
    fw.set_roi_target(None)
    return MAV_RESULT_ACCEPTED


def cmd_do_set_roi(ctx: Context, cmd: Command, out: list[Message]) -> int:
    """The older form: param1 MAV_ROI_LOCATION (location in param5-7) or MAV_ROI_NONE."""
    if cmd.p1 == mavlink.MAV_ROI_NONE:
        return cmd_do_set_roi_none(ctx, cmd, out)
    if cmd.p1 == mavlink.MAV_ROI_LOCATION:
        return cmd_do_set_roi_location(ctx, cmd, out)
    return MAV_RESULT_UNSUPPORTED


def cmd_request_autopilot_capabilities(ctx: Context, cmd: Command, out: list[Message]) -> int:
    out.append(telemetry.msg_AUTOPILOT_VERSION(ctx.fw))
    return MAV_RESULT_ACCEPTED


def cmd_do_send_banner(ctx: Context, cmd: Command, out: list[Message]) -> int:
    """MAV_CMD_DO_SEND_BANNER: the firmware and frame as STATUSTEXTs, as ArduCopter's send_banner."""
    for text in banner(ctx.fw.params):
        ctx.fw.statustext(SEV_INFO, text)
    return MAV_RESULT_ACCEPTED


def cmd_get_home_position(ctx: Context, cmd: Command, out: list[Message]) -> int:
    out.append(telemetry.msg_HOME_POSITION(ctx.fw))
    return MAV_RESULT_ACCEPTED


def cmd_preflight_reboot_shutdown(ctx: Context, cmd: Command, out: list[Message]) -> int:
    fw = ctx.fw
    if cmd.p1 not in (1.0, 3.0):
        return MAV_RESULT_UNSUPPORTED if cmd.p1 == 2.0 else MAV_RESULT_ACCEPTED   # 0: do nothing
    if fw.armed:
        return _refuse(ctx, "Reboot: disarm first", MAV_RESULT_DENIED)
    fw.statustext(SEV_INFO, "Rebooting")
    fw.request_reboot()
    return MAV_RESULT_ACCEPTED


def cmd_mission_start(ctx: Context, cmd: Command, out: list[Message]) -> int:
    fw = ctx.fw
    count = fw.missions.count(MISSION)
    if not fw.missions.flight_items():
        return _refuse(ctx, "Mission start: no mission loaded", MAV_RESULT_DENIED)
    first = int(cmd.p1) if math.isfinite(cmd.p1) and fw.missions.first_seq() <= cmd.p1 < count and cmd.p1 >= 1 \
        else None
    if fw.mode.number != ModeNumber.AUTO:
        ok, _ = fw.set_mode(ModeNumber.AUTO, ModeReason.GCS_COMMAND)
        if not ok:
            return REFUSED
    if not fw.armed:
        return _refuse(ctx, "Mission start: arm first", MAV_RESULT_DENIED)
    fw.mission_start(first)
    return MAV_RESULT_ACCEPTED


def cmd_do_set_mission_current(ctx: Context, cmd: Command, out: list[Message]) -> int:
    if not math.isfinite(cmd.p1) or not set_current(ctx, int(cmd.p1)):
        return _refuse(ctx, f"Set mission current: no item {cmd.p1:g}", MAV_RESULT_DENIED)
    return MAV_RESULT_ACCEPTED


def cmd_do_pause_continue(ctx: Context, cmd: Command, out: list[Message]) -> int:
    """GCS_MAVLINK_Copter::handle_command_pause_continue: 0 pauses, 1 resumes the current mode's movement."""
    fw = ctx.fw
    if not math.isfinite(cmd.p1):
        return MAV_RESULT_DENIED
    action = int(cmd.p1) & 0xFF                          # ArduCopter reads (uint8_t) param1
    if action == 0:
        if fw.pause():
            return MAV_RESULT_ACCEPTED
        fw.statustext(SEV_INFO, "Failed to pause")
        return MAV_RESULT_FAILED
    if action == 1:
        if fw.resume():
            return MAV_RESULT_ACCEPTED
        fw.statustext(SEV_INFO, "Failed to resume")
        return MAV_RESULT_FAILED
    return MAV_RESULT_DENIED


COMMANDS = {
    mavlink.MAV_CMD_DO_PAUSE_CONTINUE: cmd_do_pause_continue,
    mavlink.MAV_CMD_MISSION_START: cmd_mission_start,
    mavlink.MAV_CMD_DO_FENCE_ENABLE: cmd_do_fence_enable,
    mavlink.MAV_CMD_DO_SET_SERVO: cmd_do_set_servo,
    mavlink.MAV_CMD_DO_SET_RELAY: cmd_do_set_relay,
    mavlink.MAV_CMD_DO_AUX_FUNCTION: cmd_do_aux_function,
    mavlink.MAV_CMD_RUN_PREARM_CHECKS: cmd_run_prearm_checks,
    mavlink.MAV_CMD_DO_MOTOR_TEST: cmd_do_motor_test,
    mavlink.MAV_CMD_DO_FLIGHTTERMINATION: cmd_do_flighttermination,
    mavlink.MAV_CMD_BATTERY_RESET: cmd_battery_reset,
    mavlink.MAV_CMD_DO_REPEAT_SERVO: cmd_do_repeat_servo,
    mavlink.MAV_CMD_DO_REPEAT_RELAY: cmd_do_repeat_relay,
    mavlink.MAV_CMD_DO_SET_ROI_LOCATION: cmd_do_set_roi_location,
    mavlink.MAV_CMD_DO_SET_ROI_NONE: cmd_do_set_roi_none,
    mavlink.MAV_CMD_DO_SET_ROI: cmd_do_set_roi,
    mavlink.MAV_CMD_DO_SET_MISSION_CURRENT: cmd_do_set_mission_current,
    mavlink.MAV_CMD_COMPONENT_ARM_DISARM: cmd_component_arm_disarm,
    mavlink.MAV_CMD_DO_SET_MODE: cmd_do_set_mode,
    mavlink.MAV_CMD_NAV_TAKEOFF: cmd_nav_takeoff,
    mavlink.MAV_CMD_NAV_LAND: cmd_nav_land,
    mavlink.MAV_CMD_NAV_RETURN_TO_LAUNCH: cmd_nav_return_to_launch,
    mavlink.MAV_CMD_DO_LAND_START: cmd_do_land_start,
    mavlink.MAV_CMD_DO_REPOSITION: cmd_do_reposition,
    mavlink.MAV_CMD_DO_CHANGE_SPEED: cmd_do_change_speed,
    mavlink.MAV_CMD_CONDITION_YAW: cmd_condition_yaw,
    mavlink.MAV_CMD_DO_SET_HOME: cmd_do_set_home,
    mavlink.MAV_CMD_SET_MESSAGE_INTERVAL: cmd_set_message_interval,
    mavlink.MAV_CMD_GET_MESSAGE_INTERVAL: cmd_get_message_interval,
    mavlink.MAV_CMD_REQUEST_MESSAGE: cmd_request_message,
    mavlink.MAV_CMD_REQUEST_AUTOPILOT_CAPABILITIES: cmd_request_autopilot_capabilities,
    mavlink.MAV_CMD_GET_HOME_POSITION: cmd_get_home_position,
    mavlink.MAV_CMD_DO_SEND_BANNER: cmd_do_send_banner,
    mavlink.MAV_CMD_PREFLIGHT_REBOOT_SHUTDOWN: cmd_preflight_reboot_shutdown,
}


def execute(ctx: Context, cmd: Command) -> list[Message]:
    """Run (or recognise a retry of) a command; returns the ACK and any replies."""
    key = (cmd.sender, cmd.command)
    done = ctx.gcs.service(ExecutedCommands)
    now = ctx.fw.time_us
    if cmd.confirmation > 0 and key in done and now - done[key][0] <= RETRY_WINDOW_US:
        return [_ack(ctx, cmd, done[key][1])]
    handler = COMMANDS.get(cmd.command)
    out: list[Message] = []
    if handler is None:
        result = MAV_RESULT_UNSUPPORTED
    else:
        result = handler(ctx, cmd, out)
    done.pop(key, None)
    done[key] = (now, result)                          # newest last: the table forgets its oldest
    while len(done) > MAX_REMEMBERED:
        del done[next(iter(done))]
    return [_ack(ctx, cmd, result)] + out


def handle_COMMAND_LONG(ctx: Context, msg: Message) -> list[Message]:
    cmd = Command(msg.command, msg.param1, msg.param2, msg.param3, msg.param4, msg.param5, msg.param6,
                  msg.param7, None, msg.confirmation, (msg.get_srcSystem(), msg.get_srcComponent()))
    return execute(ctx, cmd)


def handle_COMMAND_INT(ctx: Context, msg: Message) -> list[Message]:
    cmd = Command(msg.command, msg.param1, msg.param2, msg.param3, msg.param4, msg.x, msg.y, msg.z,
                  msg.frame, 0, (msg.get_srcSystem(), msg.get_srcComponent()))
    return execute(ctx, cmd)


def handle_SET_MODE(ctx: Context, msg: Message) -> list[Message]:
    """The SET_MODE message (older scripts); ArduPilot acknowledges it with COMMAND_ACK(11)."""
    result = _set_mode_common(ctx, msg.base_mode, msg.custom_mode)
    return [mavlink.MAVLink_command_ack_message(mavlink.MAVLINK_MSG_ID_SET_MODE, result, 0, 0,
                                                msg.get_srcSystem(), msg.get_srcComponent())]


HANDLERS = {"COMMAND_LONG": handle_COMMAND_LONG, "COMMAND_INT": handle_COMMAND_INT, "SET_MODE": handle_SET_MODE}
