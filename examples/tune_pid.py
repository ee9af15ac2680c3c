"""Tune a PID gain live: change ATC_ANG_RLL_P in flight with PARAM_SET and watch a 10 degree roll step.

    xquad-sitl                                      # terminal 1
    python examples/tune_pid.py                     # terminal 2: a table of rise time and overshoot per gain
    python examples/tune_pid.py --plot roll.png     # ... and the responses drawn (needs matplotlib)

The vehicle hovers at 10 m in GUIDED; for each gain it flies a roll step with SET_ATTITUDE_TARGET
(thrust 0.5 = hold altitude, as ArduCopter reads it), records ATTITUDE at 100 Hz, then flies back to
the hover point.  Time is the vehicle's own (time_boot_ms), so the figures do not depend on --speedup.
The original gain is put back at the end.
"""
import argparse
import math

from pymavlink import mavutil

L = mavutil.mavlink
GAIN, VALUES = "ATC_ANG_RLL_P", (3.0, 6.0, 12.0)           # within ArduCopter's range, 3-12
STEP_DEG, STEP_S = 10.0, 1.5

ap = argparse.ArgumentParser()
ap.add_argument("url", nargs="?", default="udpin:0.0.0.0:14550")
ap.add_argument("--plot", metavar="PNG", help="draw the step responses to this file")
args = ap.parse_args()

m = mavutil.mavlink_connection(args.url)
m.wait_heartbeat()
m.recv_match(type="SYS_STATUS", blocking=True,
             condition=f"SYS_STATUS.onboard_control_sensors_health & {L.MAV_SYS_STATUS_PREARM_CHECK}")
# ATTITUDE at 100 Hz (interval in microseconds), for a well-sampled response
m.mav.command_long_send(m.target_system, m.target_component, L.MAV_CMD_SET_MESSAGE_INTERVAL, 0,
                        L.MAVLINK_MSG_ID_ATTITUDE, 10_000, 0, 0, 0, 0, 0)


def set_param(name: str, value: float) -> float:
    """PARAM_SET, then wait for the vehicle's PARAM_VALUE echo (what it actually stored)."""
    m.mav.param_set_send(m.target_system, m.target_component, name.encode(), value, L.MAV_PARAM_TYPE_REAL32)
    return m.recv_match(type="PARAM_VALUE", blocking=True, condition=f"PARAM_VALUE.param_id == '{name}'").param_value


def get_param(name: str) -> float:
    m.mav.param_request_read_send(m.target_system, m.target_component, name.encode(), -1)
    return m.recv_match(type="PARAM_VALUE", blocking=True, condition=f"PARAM_VALUE.param_id == '{name}'").param_value


def hover_at(north: float, east: float, down: float) -> None:
    m.mav.set_position_target_local_ned_send(0, m.target_system, m.target_component, L.MAV_FRAME_LOCAL_NED,
                                             0b0000_1101_1111_1000, north, east, down, 0, 0, 0, 0, 0, 0, 0, 0)
    m.recv_match(type="LOCAL_POSITION_NED", blocking=True,
                 condition=f"abs(LOCAL_POSITION_NED.x - {north}) + abs(LOCAL_POSITION_NED.y - {east}) < 0.2 and "
                           f"abs(LOCAL_POSITION_NED.z - {down}) < 0.2 and abs(LOCAL_POSITION_NED.vy) < 0.1")


def attitude_q(roll: float, pitch: float, yaw: float) -> list[float]:
    cr, sr, cp, sp, cy, sy = (f(a / 2) for a in (roll, pitch, yaw) for f in (math.cos, math.sin))
    return [cr * cp * cy + sr * sp * sy, sr * cp * cy - cr * sp * sy, cr * sp * cy + sr * cp * sy,
            cr * cp * sy - sr * sp * cy]


def roll_step(yaw: float) -> list[tuple[float, float]]:
    """Level for 0.5 s, then STEP_DEG of roll until STEP_S after the roll has answered (passed 10 % of the
    step: a script that reads its telemetry late sends the step late in the vehicle's time, so the window
    is counted from the answer, not from the send); returns (t [s] from the step, roll [deg])."""
    samples, t0, answered, resend = [], None, None, 0.0
    while True:
        a = m.recv_match(type="ATTITUDE", blocking=True)
        t = a.time_boot_ms * 1e-3
        if t0 is None:
            t0 = t + 0.5
        if answered is None and t >= t0 and math.degrees(a.roll) >= 0.1 * STEP_DEG:
            answered = t
        if (answered is not None and t >= answered + STEP_S) or t >= t0 + 10 * STEP_S:
            return samples
        if t >= resend:                   # a fresh setpoint every 0.1 s of vehicle time (GUID_TIMEOUT is 3 s)
            roll = math.radians(STEP_DEG) if t >= t0 else 0.0
            m.mav.set_attitude_target_send(0, m.target_system, m.target_component, 0b0000_0111,   # ignore rates
                                           attitude_q(roll, 0.0, yaw), 0, 0, 0, 0.5)
            resend = t + 0.1
        if t >= t0:
            samples.append((t - t0, math.degrees(a.roll)))


def metrics(samples):
    rise_start = next((t for t, r in samples if r >= 0.1 * STEP_DEG), None)
    rise_end = next((t for t, r in samples if r >= 0.9 * STEP_DEG), None)
    if rise_start is None or rise_end is None:
        raise SystemExit(f"the roll never reached 90 % of the {STEP_DEG:g} degree step")
    peak = max(r for _, r in samples)
    return rise_end - rise_start, max(0.0, peak - STEP_DEG) / STEP_DEG * 100


m.set_mode("GUIDED")
m.arducopter_arm()
m.motors_armed_wait()
m.mav.command_long_send(m.target_system, m.target_component, L.MAV_CMD_NAV_TAKEOFF, 0, 0, 0, 0, 0, 0, 0, 10)
hover_at(0, 0, -10)
yaw = m.recv_match(type="ATTITUDE", blocking=True).yaw
original = get_param(GAIN)
responses = {}
print(f"{GAIN:>14s} | rise 10-90 % | overshoot")
for value in VALUES:
    stored = set_param(GAIN, value)              # live: the controller uses it from its next loop
    responses[stored] = roll_step(yaw)
    rise, overshoot = metrics(responses[stored])
    print(f"{stored:14.2f} | {rise:10.3f} s | {overshoot:7.1f} %")
    hover_at(0, 0, -10)
set_param(GAIN, original)
print(f"{GAIN} back to {original:g}")
m.set_mode("LAND")
m.motors_disarmed_wait()

if args.plot:
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(figsize=(8, 4.5), constrained_layout=True)
    for value, samples in responses.items():
        ax.plot([t for t, _ in samples], [r for _, r in samples], label=f"{GAIN} = {value:g}")
    ax.axhline(STEP_DEG, color="k", ls="--", lw=0.8)
    ax.set_xlabel("time from the step [s]")
    ax.set_ylabel("roll [deg]")
    ax.set_title(f"{STEP_DEG:g} degree roll step in GUIDED, tuned live with PARAM_SET")
    ax.grid(alpha=0.3)
    ax.legend()
    fig.savefig(args.plot, dpi=100)
    print(f"wrote {args.plot}")
