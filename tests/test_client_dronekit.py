"""DroneKit 2.9.2 (the client many published scripts still use) flying the emulator over loopback UDP."""

import json
import subprocess
import sys
from pathlib import Path

import pytest
from emuproc import Emu, assert_clean_exit

from autopilot.params import ParameterRegistry

DEFAULT_RATE_P = ParameterRegistry.from_defaults()["ATC_RAT_RLL_P"]   # (the shipped gain)

SCRIPT = Path(__file__).resolve().parent / "clients" / "dronekit_flight.py"


def test_dronekit_connects_arms_takes_off_goes_to_sets_a_parameter_and_returns(tmp_path):
    e = Emu(tmp_path, speedup=5)
    try:
        r = subprocess.run([sys.executable, str(SCRIPT), f"udpin:127.0.0.1:{e.port}"], capture_output=True,
                           text=True, timeout=300)
    finally:
        ended = e.stop()
    assert r.returncode == 0, r.stdout + r.stderr
    out = json.loads(r.stdout.strip().splitlines()[-1])
    assert out["version"] == "APM:Copter-4.5.0" and out["gps_fix"] == 3
    assert out["param_count"] > 150 and out["rate_roll_p"] == pytest.approx(DEFAULT_RATE_P)
    assert out["north_m"] == pytest.approx(22.26, abs=0.5)
    assert out["local_north_m"] == pytest.approx(22.26, abs=0.5)         # LOCAL_POSITION_NED from home
    assert out["rate_roll_p_after"] == 0.25
    assert out["final_alt"] < 0.2 and max(abs(v) for v in out["final_local"]) < 1.0
    assert out["modes"] == ["GUIDED", "RTL"]         # from STABILIZE, the boot mode
    assert_clean_exit(*ended)
