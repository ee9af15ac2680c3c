"""pytest plugin of xquad-sitl: the ``xquad_emulator`` and ``xquad_swarm`` fixtures (see :mod:`sitl.api.testing`)."""

import pytest


@pytest.fixture
def xquad_emulator(tmp_path):
    """A running emulator (10x real time) on free loopback ports; ``.udp_url``, ``.tcp_url``, ``.mavsdk_url``."""
    from sitl.api.testing import running_emulator
    with running_emulator(speedup=10.0, workdir=str(tmp_path)) as emu:
        yield emu


@pytest.fixture
def xquad_swarm(tmp_path, request):
    """Three vehicles in one process (10x real time), 10 m apart: ``.udp_url`` (all of them, by system id 1..3),
    ``.tcp_urls[i]`` (vehicle i).  Another count: ``@pytest.mark.parametrize("xquad_swarm", [N], indirect=True)``."""
    from sitl.api.testing import running_swarm
    count = getattr(request, "param", 3)
    with running_swarm(count, speedup=10.0, workdir=str(tmp_path)) as swarm:
        yield swarm
