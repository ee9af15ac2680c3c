"""ArduPilot's AP_ServoRelayEvents: DO_REPEAT_SERVO and DO_REPEAT_RELAY.

One event at a time (a new one replaces it): a servo output toggled between
the commanded PWM and its trim, or a relay toggled, ``repeat`` times a cycle,
each half cycle ``cycle_time / 2`` long; updated at 50 Hz as ArduPilot's
``update_events``.  Time is the firmware's simulated time.
"""

from __future__ import annotations

from typing import Protocol


class ServoVehicle(Protocol):
    """What DO_REPEAT_SERVO / DO_REPEAT_RELAY drive."""

    @property
    def relays(self) -> list[bool]: ...

    def set_servo(self, channel: int, pwm: int) -> str | None: ...
    def set_relay(self, instance: int, on: bool) -> str | None: ...

SERVO_TRIM_US = 1500          # SERVOn_TRIM's default: this firmware keeps no per-output trim


class ServoRelayEvents:
    def __init__(self) -> None:
        self.kind: str | None = None        # "servo" or "relay" while an event runs
        self.channel = 0
        self.pwm = 0
        self.toggles_left = 0               # two per cycle; negative: forever
        self.half_cycle_us = 0
        self.last_us: int | None = None

    def start(self, kind: str, channel: int, pwm: int, cycles: int, cycle_time_us: int) -> None:
        self.kind, self.channel, self.pwm = kind, channel, pwm
        self.toggles_left = cycles * 2
        self.half_cycle_us = cycle_time_us // 2
        self.last_us = None                  # the first toggle at once

    @property
    def idle(self) -> bool:
        """No repeat under way: :meth:`update` does nothing."""
        return self.kind is None or self.toggles_left == 0

    def update(self, fw: ServoVehicle, now_us: int) -> None:
        if self.kind is None or self.toggles_left == 0:
            return
        if self.last_us is not None and now_us - self.last_us < self.half_cycle_us:
            return
        self.last_us = now_us
        if self.kind == "servo":
            value = SERVO_TRIM_US if self.toggles_left & 1 else self.pwm
            fw.set_servo(self.channel, value)
        else:
            fw.set_relay(self.channel, not fw.relays[self.channel])
        if self.toggles_left > 0:
            self.toggles_left -= 1
