"""The flight core: the firmware's fast loop (:mod:`autopilot.core`), the sensors and the physics as one
function over flat arrays (:mod:`sitl.core.flightcore`), for one vehicle or a batch of many
(:mod:`sitl.core.batch`), compiled by numba (:mod:`sitl.core.jit`) or run as plain Python."""
