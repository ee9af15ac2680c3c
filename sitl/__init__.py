"""xquad-sitl's simulator side: the simulated world, the compiled flight core, the link to clients, the
application and its Python API, in one folder each --

* :mod:`sitl.world` -- airframe, physics (the paper's model), vehicle, weather, battery, sensors;
* :mod:`sitl.core` -- the flight core: the firmware's fast loop, sensors and physics over flat arrays,
  compiled by numba, for one vehicle or a batch;
* :mod:`sitl.link` -- UDP and TCP endpoints, the eeprom and mission files, the flight logs;
* :mod:`sitl.app` -- the composition root (:class:`~sitl.app.harness.Harness`), the running emulator and
  the command line;
* :mod:`sitl.api` -- the Python API: the socket-free :class:`~sitl.api.simulator.Simulator`, an emulator
  in the background of a test, pytest fixtures;
* :mod:`sitl.analysis` -- step responses, the robust tuner, sweeps, the fuzzer.

The names most scripts need come from here: ``from sitl import Simulator`` (also ``Swarm``, ``Batch``,
``Harness``, ``State``, ``load_airframe``, ``running_emulator``, ``running_swarm``), imported when first
asked for.
"""

_EXPORTS = {"Simulator": "sitl.api.simulator", "Swarm": "sitl.api.swarm", "running_emulator": "sitl.api.testing",
            "running_swarm": "sitl.api.testing",
            "Harness": "sitl.app.harness", "Batch": "sitl.core.batch", "State": "sitl.world.dynamics",
            "load_airframe": "sitl.world.airframe"}

__all__ = sorted(_EXPORTS)


def __getattr__(name):
    module = _EXPORTS.get(name)
    if module is None:
        raise AttributeError(f"module 'sitl' has no attribute {name!r}")
    import importlib
    return getattr(importlib.import_module(module), name)
