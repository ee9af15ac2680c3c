"""Parameter defaults and airframe files of xquad-sitl (installed as ``xquad_params``).

This folder holds data, not code: ``*.yaml`` are the emulated firmware's
parameter groups (names, types, defaults, ranges, units, descriptions) and
``airframes/*.yaml`` the simulated vehicles.  It is a package only so that the
files ship inside the wheel and can be found with :mod:`importlib.resources`.
"""
