"""SYSTEMID (25) closed-loop, lockstep: the chirp, where it goes, when it stops, what the log holds."""

import math

import pytest
from mavclient import Client
from test_logger import records
from test_stick_modes import airborne, hold_rc

from autopilot.hal import MemoryLogStore
from autopilot.modes.systemid import chirp
from sitl.app.harness import Harness


def test_the_chirp_is_ardupilots_two_cycles_then_a_log_sweep_within_the_fades():
    args = dict(magnitude=10.0, f_start=0.5, f_stop=5.0, fade_in=2.0, fade_out=1.0, const_freq=4.0, record=20.0)
    assert chirp(0.0, **args) == (0.0, 2 * math.pi * 0.5)
    assert chirp(1.0, **args)[0] == pytest.approx(0.5 * 10 * math.sin(math.pi * 1.0 - math.pi * 4.0))
    assert chirp(3.5, **args)[1] == pytest.approx(math.pi)                        # still the start frequency
    assert chirp(20.0, **args)[1] == pytest.approx(2 * math.pi * 5.0)            # the stop frequency at the end
    assert chirp(12.0, **args)[1] == pytest.approx(2 * math.pi * 0.5 * 10 ** 0.5)  # half-way in log frequency
    assert max(abs(chirp(t / 100, **args)[0]) for t in range(2001)) <= 10.0
    assert chirp(25.0, **args)[0] == 0.0


def sysid(axis: int, magnitude: float, **extra) -> Client:
    store = MemoryLogStore()
    c = Client(Harness(log_store=store))
    p = c.fw.params
    settings = dict(SID_AXIS=axis, SID_MAGNITUDE=magnitude, SID_F_START_HZ=0.5, SID_F_STOP_HZ=4.0,
                    SID_T_FADE_IN=1.0, SID_T_REC=10.0, SID_T_FADE_OUT=1.0)
    for name, value in {**settings, **extra}.items():
        p.set(name, value)
    c.store = store
    airborne(c, 2)                                          # ALT_HOLD at 10 m, sticks centred
    return c


def texts(c):
    return [t for _, _, t in c.fw.events]


def test_sid_axis_0_is_refused():
    c = Client()
    c.run(1.0)
    assert c.fw.set_mode(25) == (False, "No axis selected, SID_AXIS = 0")
    assert "Mode change to SYSTEMID failed: init failed" in texts(c)


def test_a_roll_angle_sweep_rolls_the_vehicle_logs_it_and_finishes(tmp_path):
    c = sysid(1, 10.0)
    assert c.fw.set_mode(25) == (True, None)
    assert "SystemID Starting: axis=1" in texts(c)
    rolls, pitches = [], []
    for _ in range(int(18 * 40)):
        hold_rc(c, 0.1, roll=1500, pitch=1500, throttle=1500, yaw=1500)
        rolls.append(math.degrees(c.fw.est.roll))
        pitches.append(math.degrees(c.fw.est.pitch))
        if "SystemID Finished" in texts(c):
            break
    assert "SystemID Finished" in texts(c)
    assert 8.0 < max(rolls) < 11.0 and -11.0 < min(rolls) < -8.0          # the 10 deg chirp, tracked
    assert max(abs(x) for x in pitches) < 2.0                             # on the roll axis only
    assert c.fw.mode.name == "SYSTEMID" and c.fw.armed and -c.fw.est.z > 5.0   # the pilot flies on
    c.fw.shutdown()
    recs = records(tmp_path, c.store.read(1, 0, c.store.logs()[0][0]))
    (setup,) = recs["SIDS"]
    assert (setup.Ax, setup.Mag, setup.FSt, setup.FSp, setup.TC) == (1, 10.0, 0.5, 4.0, 4.0)
    sidd = recs["SIDD"]
    assert max(m.Targ for m in sidd) == pytest.approx(10.0, abs=0.05) and max(m.F for m in sidd) > 3.9
    assert len(sidd) > 100 * 14                                           # 100 Hz over the test


def test_a_mixer_roll_sweep_moves_the_roll_through_the_rate_loop_output():
    c = sysid(10, 0.6, SID_F_START_HZ=0.2)
    assert c.fw.set_mode(25) == (True, None)
    rolls, mixes = [], []
    for _ in range(60):
        hold_rc(c, 0.1, roll=1500, pitch=1500, throttle=1500, yaw=1500)
        rolls.append(math.degrees(c.fw.est.roll))
        mixes.append(c.fw.cascade.sysid_mix)
    assert max(m[0] for m in mixes) > 0.3 and all(m[1:] == (0.0, 0.0) for m in mixes)
    assert max(rolls) > 4.0 and min(rolls) < -4.0          # against the attitude loop, which fights it


def test_a_sweep_past_angle_max_is_stopped_and_the_vehicle_levels_out():
    c = sysid(1, 45.0, SID_F_START_HZ=0.2)                  # 45 deg asked, ANGLE_MAX is 30
    assert c.fw.set_mode(25) == (True, None)
    for _ in range(100):
        hold_rc(c, 0.1, roll=1500, pitch=1500, throttle=1500, yaw=1500)
        if any(t.startswith("SystemID Stopped: lean=") for t in texts(c)):
            break
    assert any(t.startswith("SystemID Stopped: lean=") for t in texts(c))
    hold_rc(c, 3.0, roll=1500, pitch=1500, throttle=1500, yaw=1500)
    assert abs(math.degrees(c.fw.est.roll)) < 2.0 and c.fw.mode.name == "SYSTEMID"


def test_a_yaw_rate_sweep_turns_the_vehicle():
    c = sysid(9, 30.0)                                                   # body yaw rate, 30 deg/s
    assert c.fw.set_mode(25) == (True, None)
    rates = []
    for _ in range(60):
        hold_rc(c, 0.1, roll=1500, pitch=1500, throttle=1500, yaw=1500)
        rates.append(math.degrees(c.fw.est.r))
    # the heading loop still holds its target and pushes back (as in ArduCopter, where the rate axes measure the
    # closed loop): about 9 of the 30 deg/s get through at 0.5 Hz (ATC_ANG_YAW_P 10)
    assert max(rates) > 7.0 and min(rates) < -7.0
