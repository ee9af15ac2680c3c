"""Signing and exposure end to end: the real process, pymavlink as the client."""

import hashlib
import socket

from emuproc import Emu, connect
from pymavlink import mavutil

ARM = 400


def ack(m, timeout=3.0):
    return m.recv_match(type="COMMAND_ACK", blocking=True, timeout=timeout)


def test_pymavlink_setup_signing_interoperates_with_signing_key(tmp_path):
    e = Emu(tmp_path, "--signing-key", "correct horse")
    try:
        m = e.tcp_connection()
        assert m.wait_heartbeat(timeout=60) is not None       # (pymavlink switches to MAVLink 2 here)
        m.setup_signing(hashlib.sha256(b"correct horse").digest(), sign_outgoing=True)
        hb = m.recv_match(type="HEARTBEAT", blocking=True, timeout=10)
        assert hb is not None and hb._signed and m.mav.signing.badsig_count == 0    # the vehicle signs
        m.mav.command_long_send(1, 1, 512, 0, 0, 0, 0, 0, 0, 0, 0)
        assert ack(m).result == 0
        plain = e.tcp_connection()
        plain.mav.command_long_send(1, 1, ARM, 0, 1, 0, 0, 0, 0, 0, 0)
        assert ack(plain) is None                             # unsigned: refused
        plain.close()
        m.close()
    finally:
        rc, out, err = e.stop()
    assert rc == 0 and "Traceback" not in err and "MAVLink signing on" in err


def test_a_stranger_cannot_command_through_the_out_socket(tmp_path):
    e = Emu(tmp_path)
    try:
        gcs = connect(e.port)
        (vehicle,) = gcs.clients                            # the emulator's --out socket, as the GCS hears it
        assert vehicle[0] == "127.0.0.1"
        stranger = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
        enc = mavutil.mavlink.MAVLink(None, srcSystem=255, srcComponent=190)
        land = mavutil.mavlink.MAVLink_command_long_message(1, 1, 176, 0, 1, 9, 0, 0, 0, 0, 0)
        stranger.sendto(land.pack(enc), vehicle)
        assert ack(gcs) is None                              # not obeyed (its ACK would have come here)
        hb = gcs.recv_match(type="HEARTBEAT", blocking=True, timeout=5)
        assert hb.custom_mode != 9
        gcs.mav.command_long_send(1, 1, 176, 0, 1, 9, 0, 0, 0, 0, 0)    # the ground station itself: obeyed
        assert ack(gcs).result == 0
        stranger.close()
    finally:
        rc, out, err = e.stop()
    assert rc == 0
