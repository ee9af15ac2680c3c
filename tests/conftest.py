import pytest
from emuproc import Emu, assert_clean_exit

from sitl.world.airframe import load_airframe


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
    assert_clean_exit(*e.stop())


