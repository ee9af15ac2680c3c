"""Flight modes with ArduCopter's numbers and behaviour, one file per mode as ArduCopter's ``mode_*.cpp``.

Each mode's ``run`` is called by the firmware's ``mode`` task (100 Hz) and writes the cascade's
:class:`~autopilot.control.Targets`.  While the vehicle is landed (``fw.land_complete``) the motors idle and
no mode flies it until a takeoff starts.  A mode refusing entry returns the reason (for STATUSTEXT).
What a mode can do is said by the capability hooks of :class:`~autopilot.modes.base.Mode`;
:func:`autopilot.modes.registry.make_modes` makes one of each.
"""
