"""A socket-free MAVLink client for protocol tests: it talks to the firmware through a HAL Link."""

from __future__ import annotations

from pymavlink.dialects.v20 import ardupilotmega as mavlink

from autopilot.hal import Link
from sitl.app.harness import Harness


class _Capture:
    def __init__(self):
        self.data = []

    def write(self, b):
        self.data.append(bytes(b))


class Client:
    def __init__(self, harness: Harness | None = None, sysid: int = 255, compid: int = 190, mavlink1: bool = False,
                 mode: int | None = 4):
        """``mode``: switched to once the vehicle has booted, as a script's first command does (default
        GUIDED; None keeps the boot mode, STABILIZE)."""
        self.h = harness if harness is not None else Harness()
        self.fw = self.h.firmware
        self.link = Link("test")
        self.channel = self.fw.gcs.add_link(self.link)
        self._cap = _Capture()
        self.mav = mavlink.MAVLink(self._cap, srcSystem=sysid, srcComponent=compid)
        self.mavlink1 = mavlink1
        self.parser = mavlink.MAVLink(None)
        self.received: list = []
        self.raw: list[bytes] = []
        if mode is not None:
            self.step()
            ok, why = self.fw.set_mode(mode)
            assert ok, why

    # sending
    def send(self, msg) -> None:
        self.mav.send(msg, force_mavlink1=self.mavlink1)
        for b in self._cap.data:
            self.link.deliver(b)
        self._cap.data.clear()

    def command_long(self, command, p1=0, p2=0, p3=0, p4=0, p5=0, p6=0, p7=0, confirmation=0, target=(1, 1)):
        self.send(mavlink.MAVLink_command_long_message(target[0], target[1], command, confirmation,
                                                       p1, p2, p3, p4, p5, p6, p7))

    def command_int(self, command, frame=0, p1=0, p2=0, p3=0, p4=0, x=0, y=0, z=0.0, target=(1, 1)):
        self.send(mavlink.MAVLink_command_int_message(target[0], target[1], frame, command, 0, 0,
                                                      p1, p2, p3, p4, x, y, z))

    # receiving
    def step(self, n: int = 1) -> list:
        new = []
        for _ in range(n):
            self.h.step()
            for data in self.link.drain():
                self.raw.append(data)
                new.extend(self.parser.parse_buffer(data) or [])
        self.received.extend(new)
        return new

    def run(self, seconds: float) -> list:
        return self.step(int(round(seconds * 400)))

    def wait(self, msg_type: str, seconds: float = 2.0, cond=lambda m: True):
        """Step until a message of ``msg_type`` satisfying ``cond`` arrives (None on timeout)."""
        for _ in range(int(seconds * 400)):
            for m in self.step():
                if m.get_type() == msg_type and cond(m):
                    return m
        return None

    def acks(self, command=None) -> list:
        return [m for m in self.received if m.get_type() == "COMMAND_ACK" and (command is None or m.command == command)]

    def texts(self) -> list[str]:
        return [m.text for m in self.received if m.get_type() == "STATUSTEXT"]

    def of_type(self, msg_type: str) -> list:
        return [m for m in self.received if m.get_type() == msg_type]
