import pytest
from emuproc import Emu

from sitl.airframe import load_airframe


@pytest.fixture(scope="session")
def table1():
    return load_airframe()


@pytest.fixture(scope="session")
def table1_plus():
    return load_airframe("table1_plus")


@pytest.fixture
def emu(tmp_path):
    """The emulator as a user runs it, on free loopback ports, stopped (SIGTERM) after the test."""
    e = Emu(tmp_path)
    yield e
    rc, out, err = e.stop()
    assert rc == 0, err
    assert "Traceback" not in err


