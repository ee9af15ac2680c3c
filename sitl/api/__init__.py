"""The Python API for scripts and tests: the socket-free :class:`~sitl.api.simulator.Simulator`, an
emulator in the background of a test (:mod:`sitl.api.testing`) and the pytest fixtures
(:mod:`sitl.api.pytest_plugin`)."""
