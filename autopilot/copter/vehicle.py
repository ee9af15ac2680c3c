"""The Copter class as its files see it (:mod:`autopilot.copter`'s modules): what the modes see of the vehicle,
and the state those files read and write between them.  The firmware satisfies it (mypy checks so where it
hands itself to each of them); they never import the firmware."""

from __future__ import annotations

from typing import Protocol

from autopilot.core import FastLoop
from autopilot.fence import Fence
from autopilot.geo import Location
from autopilot.hal import KeyStorage, Storage
from autopilot.mavlink.gcs import GCS
from autopilot.modes.base import Mode, ModeVehicle
from autopilot.motor_test import MotorTest
from autopilot.persistence import Done, Persistence
from autopilot.scheduler import Scheduler
from autopilot.servo_events import ServoRelayEvents


class Copter(ModeVehicle, Protocol):
    armed: bool
    land_complete: bool
    home: Location                                # (set when arming on the ground)
    home_ned: tuple[float, float, float]
    time_us: int
    reboot_requested: bool
    yaw_initialised: bool                         # the heading target taken from the first valid estimate
    boot_messages: list[str]                      # what the vehicle says once a ground station listens

    @property
    def modes(self) -> dict[int, Mode]: ...
    @property
    def boot_mode(self) -> Mode: ...
    @property
    def params_applied(self) -> int: ...          # the parameters' version the subsystems were configured with
    @property
    def radio_failsafe(self) -> bool: ...
    @property
    def gcs(self) -> GCS: ...
    @property
    def fence(self) -> Fence: ...
    @property
    def motor_test(self) -> MotorTest: ...
    @property
    def scheduler(self) -> Scheduler: ...
    @property
    def servo_events(self) -> ServoRelayEvents: ...
    @property
    def fast(self) -> FastLoop: ...
    @property
    def storage(self) -> Storage: ...
    @property
    def key_storage(self) -> KeyStorage | None: ...
    @property
    def persistence(self) -> Persistence: ...

    def fence_zones(self) -> Fence: ...
    def set_param_durably(self, name: str, value: float | int, done: Done) -> None: ...
    def motors_active(self) -> bool: ...
