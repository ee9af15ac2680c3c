"""Transport endpoints and framing under bad input: loopback sockets on OS-assigned ports."""

import socket
import time

from pymavlink.dialects.v20 import ardupilotmega as mavlink

from autopilot.mavlink.codec import FrameDecoder
from sitl.link import network
from sitl.link.network import DATAGRAM_BYTES, TcpServer, UdpIn, UdpOut


def frames(n, start=0):
    enc = mavlink.MAVLink(None, srcSystem=255, srcComponent=190)
    return [mavlink.MAVLink_command_long_message(1, 1, 400, 0, i, 0, 0, 0, 0, 0, 0).pack(enc)
            for i in range(start, start + n)]


def drain(dec):
    out = []
    while (got := dec.next()) is not None:
        out.append(got[0])
    return out


def test_a_stray_stx_byte_costs_one_byte_not_the_packets_behind_it():
    for stray in (b"\xfd", b"\xfe", b"\xfd\x09", b"\xfe\xfe\xfd"):
        dec = FrameDecoder()
        dec.feed(stray + b"".join(frames(10)))
        got = drain(dec)
        assert [int(m.param1) for m in got] == list(range(10)), stray
        assert dec.bad_bytes == len(stray)


def test_frames_split_anywhere_in_a_stream_come_out_whole_and_in_order():
    data = b"garbage" + b"".join(frames(20)) + b"\xfd\x05"
    dec, got = FrameDecoder(), []
    for i in range(0, len(data), 7):
        dec.feed(data[i:i + 7])
        got += drain(dec)
    assert [int(m.param1) for m in got] == list(range(20))
    assert dec.buffered <= 2                        # only the incomplete tail waits


def test_a_corrupted_frame_is_dropped_and_its_neighbours_kept():
    f = frames(3)
    bad = bytearray(f[1])
    bad[12] ^= 0xFF                                  # payload byte: CRC fails
    dec = FrameDecoder()
    dec.feed(f[0] + bytes(bad) + f[2])
    assert [int(m.param1) for m in drain(dec)] == [0, 2]


def test_unknown_message_ids_are_not_frames():
    f = bytearray(frames(1)[0])
    f[7] = 0x42                                      # message id 0x42004c: unknown, CRC cannot be checked
    dec = FrameDecoder()
    dec.feed(bytes(f) + frames(1, 5)[0])
    assert [int(m.param1) for m in drain(dec)] == [5]


def _udp_client():
    s = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
    s.bind(("127.0.0.1", 0))
    s.settimeout(2.0)
    return s


def test_out_endpoint_binds_loopback_and_hears_only_its_client():
    client = _udp_client()
    ep = UdpOut("127.0.0.1", client.getsockname()[1])
    try:
        assert ep.sock.getsockname()[0] == "127.0.0.1"
        stranger = _udp_client()
        stranger.sendto(b"from a stranger", ep.sock.getsockname())
        client.sendto(b"from the client", ep.sock.getsockname())
        time.sleep(0.05)
        ep.poll()
        assert ep.link.read() == [b"from the client"]
        assert ep.refused == 0          # (the connected socket: the kernel drops the stranger's datagram itself)
    finally:
        ep.close()


def test_frames_written_between_flushes_go_in_as_few_datagrams_as_fit():
    """As ArduPilot SITL's UDP ports: whole frames, up to DATAGRAM_BYTES a datagram, never one split."""
    client = _udp_client()
    ep = UdpOut("127.0.0.1", client.getsockname()[1])
    try:
        frames = [bytes([i]) * 100 for i in range(250)]                  # 25 kB of 100-byte frames
        for frame in frames[:50]:
            ep.link.write(frame)
        ep.link.write_frames(b"".join(frames[50:]), [100 * (k + 1) for k in range(200)], [0] * 200)
        ep.flush()
        got = [client.recv(65535) for _ in range(3)]
        assert [len(d) for d in got] == [DATAGRAM_BYTES, DATAGRAM_BYTES, 5000]
        assert b"".join(got) == b"".join(frames)
    finally:
        ep.close()
        client.close()


def test_out_endpoint_whose_client_is_not_listening_stops_its_flush_at_the_refusal():
    gone = _udp_client()
    port = gone.getsockname()[1]
    gone.close()                                     # nobody listens there now: ICMP port unreachable
    ep = UdpOut("127.0.0.1", port)
    big = DATAGRAM_BYTES // 2 + 1                     # (each write a datagram of its own: frames are bundled)
    try:
        for _ in range(3):
            for i in range(5):
                ep.link.write(b"telemetry %d" % i + bytes(big))
            ep.flush()                               # the first datagram goes, the refusal stops the rest
        assert ep.unheard >= 2 and ep.errors == 0
        client = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
        client.bind(("127.0.0.1", port))             # a client listens there again: every datagram reaches it
        client.settimeout(1.0)
        try:
            ep.flush()                               # (a refusal still pending from before is taken here)
            for i in range(5):
                ep.link.write(b"again %d" % i + bytes(big))
            ep.flush()
            got = [client.recv(65535) for _ in range(5)]
            assert got == [b"again %d" % i + bytes(big) for i in range(5)]
        finally:
            client.close()
    finally:
        ep.close()


def test_in_endpoint_keeps_its_talking_peers_when_strangers_flood_the_table():
    ep = UdpIn("127.0.0.1", 0)
    addr = ep.sock.getsockname()
    gcs = _udp_client()
    try:
        gcs.sendto(b"gcs", addr)
        time.sleep(0.02)
        ep.poll()
        strangers = [_udp_client() for _ in range(network.MAX_PEERS + 4)]
        for s in strangers:
            s.sendto(b"x", addr)
        time.sleep(0.05)
        ep.poll()
        ep.link.read()
        assert gcs.getsockname() in ep.peers and len(ep.peers) == network.MAX_PEERS
        assert ep.refused == 5                       # the table was full for the last five
        ep.link.write(b"telemetry")
        ep.flush()
        assert gcs.recv(100) == b"telemetry"         # the ground station is still answered
    finally:
        ep.close()


def test_a_socket_is_not_read_while_its_link_has_a_backlog():
    client = _udp_client()
    ep = UdpOut("127.0.0.1", client.getsockname()[1])
    try:
        for _ in range(3 * network.RX_BACKLOG):
            client.sendto(b"m", ep.sock.getsockname())
        time.sleep(0.05)
        ep.poll()
        assert ep.link.pending() == network.RX_BACKLOG
        ep.poll()
        assert ep.link.pending() == network.RX_BACKLOG     # nothing more until the firmware reads
        ep.link.read()
        ep.poll()
        assert ep.link.pending() == network.RX_BACKLOG
    finally:
        ep.close()


def test_tcp_connections_beyond_the_limit_are_closed_at_once(caplog):
    server = TcpServer("127.0.0.1", 0)
    port = server.sock.getsockname()[1]
    socks = []
    try:
        for _ in range(network.MAX_TCP_CLIENTS + 3):
            socks.append(socket.create_connection(("127.0.0.1", port), timeout=2.0))
        time.sleep(0.05)
        server.accept()
        assert len(server.clients) == network.MAX_TCP_CLIENTS and server.refused == 3
        assert len([r for r in caplog.records if "refused" in r.getMessage()]) == 1    # logged once, not 3 times
        for s in socks[-3:]:
            assert s.recv(10) == b""                 # closed by the emulator
        socks[0].close()
        time.sleep(0.05)
        server.poll()
        server.reap()
        socks.append(socket.create_connection(("127.0.0.1", port), timeout=2.0))
        time.sleep(0.05)
        assert len(server.accept()) == 1            # a freed place is taken again
    finally:
        for s in socks:
            s.close()
        server.close()


def test_a_flood_is_read_at_most_at_the_wall_clock_budget(monkeypatch):
    monkeypatch.setattr(network, "RX_DATAGRAM_BURST", 50)      # small enough for the kernel's buffer to hold
    monkeypatch.setattr(network, "RX_DATAGRAMS_PER_S", 1.0)
    client = _udp_client()
    ep = UdpOut("127.0.0.1", client.getsockname()[1])
    try:
        for _ in range(150):
            client.sendto(b"m", ep.sock.getsockname())
        time.sleep(0.05)
        got = 0
        for _ in range(20):                          # the firmware reads every tick; the burst runs out
            ep.poll()
            got += len(ep.link.read())
        assert 50 <= got <= 52 and ep.dropped >= 1
    finally:
        ep.close()


def test_unpaced_the_input_budget_runs_on_simulated_time(monkeypatch):
    """At --speedup max a ground station's 50 Hz stream is many datagrams a wall second: the budget's clock
    is the simulated time then (whichever went faster), so the stream is taken whole -- and a flood still
    costs at most the budget per simulated second."""
    monkeypatch.setattr(network, "RX_DATAGRAM_BURST", 10)
    monkeypatch.setattr(network, "RX_DATAGRAMS_PER_S", 100.0)
    client = _udp_client()
    ep = UdpOut("127.0.0.1", client.getsockname()[1])
    try:
        got = 0
        sim_us = 0
        for _ in range(60):                             # 3 simulated seconds in a few wall milliseconds
            client.sendto(b"m", ep.sock.getsockname())
            time.sleep(0.0005)
            sim_us += 50_000
            ep.poll(sim_us)
            got += len(ep.link.read())
        assert got == 60 and ep.dropped == 0             # 20 a simulated second: within 100
        for _ in range(300):                             # a flood, 300 in the next simulated second
            client.sendto(b"m", ep.sock.getsockname())
        time.sleep(0.05)
        for _ in range(20):
            sim_us += 50_000
            ep.poll(sim_us)
            got += len(ep.link.read())
        assert 60 + 100 <= got <= 60 + 100 + 10 + 5 and ep.dropped >= 1      # (the burst left, and a poll's rounding)
    finally:
        ep.close()
        client.close()


def test_readiness_reads_only_sockets_the_os_says_have_input():
    import socket

    from sitl.link.network import Readiness, UdpIn
    r = Readiness()
    ep = UdpIn("127.0.0.1", 0)
    ep.watch(r)
    port = ep.sock.getsockname()[1]
    r.refresh()
    ep.poll()
    assert ep.link.pending() == 0 and ep.sock not in r.ready
    with socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as s:
        s.sendto(b"\xfd hello", ("127.0.0.1", port))
        for _ in range(100):
            r.refresh()
            if ep.sock in r.ready:
                break
        ep.poll()
    assert ep.link.pending() == 1
    ep.close()                                  # unregistered before it is closed: the selector stays usable
    r.refresh()
    assert r.ready == set()
    r.close()


def test_an_endpoint_without_a_port_is_refused_naming_the_form_the_option_takes():
    import pytest
    assert network.parse_tcp_endpoint("tcp:localhost:5760", "--serve") == ("localhost", 5760)
    assert network.parse_endpoint("udp:127.0.0.1:14550", "--out") == ("127.0.0.1", 14550)
    with pytest.raises(network.EndpointError, match=r"--serve 'tcp:localhost': expected tcp:HOST:PORT"):
        network.parse_tcp_endpoint("tcp:localhost", "--serve")
    with pytest.raises(network.EndpointError, match=r"--out 'localhost': expected udp:HOST:PORT"):
        network.parse_endpoint("localhost", "--out")
    with pytest.raises(network.EndpointError, match="expected tcp:HOST:PORT"):
        network.parse_tcp_endpoint("udp:localhost:5760", "--serve")
