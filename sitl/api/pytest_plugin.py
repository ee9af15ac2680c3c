"""pytest plugin of xquad-sitl: the ``xquad_emulator`` fixture (see :mod:`sitl.api.testing`)."""

import pytest


@pytest.fixture
def xquad_emulator(tmp_path):
    """A running emulator (10x real time) on free loopback ports; ``.udp_url``, ``.tcp_url``, ``.mavsdk_url``."""
    from sitl.api.testing import running_emulator
    with running_emulator(speedup=10.0, workdir=str(tmp_path)) as emu:
        yield emu
