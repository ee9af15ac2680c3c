import pytest

from sitl.airframe import load_airframe


@pytest.fixture(scope="session")
def table1():
    return load_airframe()


@pytest.fixture(scope="session")
def table1_plus():
    return load_airframe("table1_plus")
