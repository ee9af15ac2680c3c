"""The emulated flight controller (firmware side of xquad-sitl).

This package never imports :mod:`sitl`.  It sees the world only through the
typed structures of :mod:`autopilot.hal` (sensor readings in, rotor commands
out), exactly as firmware sees hardware.  ``tests/test_architecture.py``
enforces the rule.
"""
