"""The simulated world of xquad-sitl: airframe, rotors, environment, sensors,
and the harness that runs the emulated firmware (:mod:`autopilot`) against it."""
