"""The application: the composition root that couples firmware and world (:mod:`sitl.app.harness`), the
running emulator with its pacing (:mod:`sitl.app.emulator`, :mod:`sitl.app.clock`) and the command line
(:mod:`sitl.app.cli`, :mod:`sitl.app.console`)."""
