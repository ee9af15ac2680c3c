"""The simulated world of xquad-sitl: airframe, rotors, environment, sensors,
and the harness that runs the emulated firmware (:mod:`autopilot`) against it.

``from sitl import Simulator`` gives the socket-free Python API
(:mod:`sitl.simulator`); :mod:`sitl.testing` runs the emulator in the
background of a test.
"""


def __getattr__(name):
    if name == "Simulator":
        from sitl.simulator import Simulator
        return Simulator
    raise AttributeError(f"module 'sitl' has no attribute {name!r}")
