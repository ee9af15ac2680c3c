"""THROW (18) closed-loop, lockstep: thrown by SIM_SHOVE_* as in ArduPilot's autotest, it catches itself."""

import math

from mavclient import Client
from test_stick_modes import hold_rc


def armed_in_throw(**params) -> Client:
    c = Client(mode=None)
    for name, value in params.items():
        c.fw.params.set(name, value)
    c.run(1.0)
    assert c.fw.set_mode(18) == (True, None)
    assert c.fw.arm() == (True, None)
    return c


def throw(c: Client, up: float = -30.0, ms: int = 500) -> None:
    c.fw.params.set("SIM_SHOVE_Z", up)
    c.fw.params.set("SIM_SHOVE_TIME", ms)


def texts(c):
    return [t for _, _, t in c.fw.events]


def test_throw_is_entered_disarmed_only():
    c = Client()
    c.run(1.0)
    assert c.fw.arm() == (True, None)
    assert c.fw.set_mode(18) == (False, "Mode change to THROW failed: init failed")


def test_waiting_for_the_throw_the_motors_are_stopped_and_it_never_auto_disarms():
    c = armed_in_throw(DISARM_DELAY=2)
    c.run(5.0)
    assert "waiting for throw" in texts(c)
    assert c.fw.armed and c.fw.cascade.out.rotor_speed == (0.0, 0.0, 0.0, 0.0)
    idling = armed_in_throw(THROW_MOT_START=1)
    idling.run(1.0)
    assert all(w > 0.0 for w in idling.fw.cascade.out.rotor_speed) and idling.h.vehicle.on_ground


def test_a_throw_upwards_is_caught_levelled_and_held_3_m_above_where_it_was_uprighted():
    c = armed_in_throw()
    c.run(1.0)
    throw(c)
    top, stages = 0.0, []
    for _ in range(12 * 10):
        c.run(0.1)
        top = max(top, -c.h.vehicle.state.z)
        stages.append(c.fw.mode.stage)
    assert texts(c)[-4:] == ["waiting for throw", "throw detected - uprighting", "uprighted - controlling height",
                             "height achieved - controlling position"]
    assert c.fw.params["SIM_SHOVE_TIME"] == 0                       # the push is over, as ArduPilot SITL
    s = c.h.vehicle.state
    assert c.fw.armed and not c.h.vehicle.on_ground and top > 8.0
    assert abs(s.vz) < 0.05 and math.hypot(s.vx, s.vy) < 0.05         # holding still
    assert 5.0 < -s.z < top and stages[-1].value == "poshold"


def test_throw_nextmode_takes_over_once_holding():
    c = armed_in_throw(THROW_NEXTMODE=5)                               # LOITER
    c.run(1.0)
    throw(c)
    hold_rc(c, 10.0, throttle=1500)                    # LOITER's throttle stick centred (the receiver's is low)
    assert c.fw.mode.name == "LOITER" and c.fw.armed and -c.h.vehicle.state.z > 5.0
    assert abs(c.h.vehicle.state.vz) < 0.1


def test_a_shove_that_flings_the_vehicle_out_of_the_world_never_stops_the_loop():
    from autopilot.hal import MemoryLogStore
    from sitl.app.harness import Harness
    c = Client(Harness(log_store=MemoryLogStore()))
    c.fw.params.set("AHRS_EKF_TYPE", 10)     # (flown on the simulator's state: no IMU survives 100 g, nor its filter)
    c.run(1.0)
    assert c.fw.arm() == (True, None) and c.fw.takeoff(5.0) == (True, None)
    c.run(5.0)
    for name, value in (("SIM_SHOVE_Z", -1000.0), ("SIM_SHOVE_X", 1000.0), ("SIM_SHOVE_TIME", 100000)):
        c.fw.params.set(name, value)
    c.run(30.0)                                   # past 100 km up: positions at the edge of the world
    assert -c.h.vehicle.state.z > 100_000 and c.h.is_finite()
    assert c.fw.gcs.build_errors == 0 and c.fw.gcs.internal_errors == 0
    assert c.of_type("GLOBAL_POSITION_INT")[-1].alt == 100_000_000          # mm AMSL, the edge
