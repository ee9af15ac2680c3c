"""Log download microservice (autopilot/mavlink/log_transfer.py), socket-free, as AP_Logger_MAVLinkLogTransfer."""

from mavclient import Client, mavlink
from test_logger import fly_and_land

from autopilot.hal import Link, MemoryLogStore
from sitl.app.harness import Harness


def vehicle(flights: int = 1) -> tuple[Client, MemoryLogStore]:
    store = MemoryLogStore()
    c = Client(Harness(log_store=store))
    c.fw.params.set("LOG_FILE_DSRMROT", 1)         # a log per flight, so there are several to list
    for _ in range(flights):
        fly_and_land(c, 1.0)
    return c, store


def entries(c: Client, start=0, end=0xFFFF) -> list:
    c.received.clear()
    c.send(mavlink.MAVLink_log_request_list_message(1, 1, start, end))
    c.step(20)
    return [m for m in c.received if m.get_type() == "LOG_ENTRY"]


def download(c: Client, log_id: int, ofs: int = 0, count: int = 0xFFFFFFFF, steps: int = 4000) -> list:
    c.received.clear()
    c.send(mavlink.MAVLink_log_request_data_message(1, 1, log_id, ofs, count))
    for _ in range(steps):
        c.step()
        data = [m for m in c.received if m.get_type() == "LOG_DATA"]
        if data and (data[-1].count < 90 or sum(m.count for m in data) >= count):
            break
    return [m for m in c.received if m.get_type() == "LOG_DATA"]


def test_no_logs_is_one_entry_with_id_0():
    c = Client(Harness(log_store=MemoryLogStore()))
    c.run(1.0)
    (e,) = entries(c)
    assert (e.id, e.num_logs, e.last_log_num, e.size) == (0, 0, 0, 0)


def test_the_list_numbers_logs_from_1_and_clamps_the_range():
    c, store = vehicle(3)
    es = entries(c)
    assert [(e.id, e.num_logs, e.last_log_num) for e in es] == [(1, 3, 3), (2, 3, 3), (3, 3, 3)]
    assert [e.size for e in es] == [size for size, _ in store.logs()]
    assert [(e.id, e.last_log_num) for e in entries(c, 2, 2)] == [(2, 2)]
    assert [e.id for e in entries(c, 0, 1)] == [1]                 # start 0 counts as 1
    assert [(e.id, e.size) for e in entries(c, 5, 2)] == [(5, 0)]  # start past end: one empty entry, then done
    assert c.fw.gcs.log_transfer.channel is None


def test_a_download_returns_the_log_byte_for_byte_and_ends_with_a_short_piece():
    c, store = vehicle(1)
    ((size, _),) = store.logs()
    data = download(c, 1)
    assert [m.ofs for m in data] == list(range(0, size + 1, 90))[:len(data)]
    assert b"".join(bytes(m.data[:m.count]) for m in data) == store.read(1, 0, size)
    # the last piece the rest of the log (a whole one when the size is a multiple of 90), every other one full
    assert data[-1].count == (size % 90 or 90) and all(m.count == 90 for m in data[:-1])
    part = download(c, 1, ofs=900, count=180)                      # a gap being filled: exactly what was asked
    assert [(m.ofs, m.count) for m in part] == [(900, 90), (990, 90)]
    assert download(c, 1, ofs=size + 500, count=90)[0].count == 0  # past the end: an empty piece
    assert download(c, 7, steps=20) == []                          # no such log: no answer


def test_requests_while_armed_are_refused_once_with_disarm_for_log_download():
    c, _ = vehicle(1)
    assert c.fw.set_mode(4) == (True, None)
    assert c.fw.arm() == (True, None)
    c.received.clear()
    for _ in range(3):
        c.send(mavlink.MAVLink_log_request_list_message(1, 1, 0, 0xFFFF))
        c.step(5)
    assert [m for m in c.received if m.get_type() == "LOG_ENTRY"] == []
    assert c.texts().count("Disarm for log download") == 1


def test_a_second_channel_is_told_a_download_is_in_progress_and_end_stops_it():
    c, store = vehicle(1)
    other = Link("other")
    c.fw.gcs.add_link(other)
    c.send(mavlink.MAVLink_log_request_data_message(1, 1, 1, 0, 0xFFFFFFFF))
    enc = mavlink.MAVLink(None, srcSystem=254, srcComponent=190)
    other.deliver(enc.log_request_list_encode(1, 1, 0, 0xFFFF).pack(enc))
    c.step(1)
    parser = mavlink.MAVLink(None)
    heard = [m for d in other.drain() for m in parser.parse_buffer(d) or []]
    assert "Log download in progress" in [m.text for m in heard if m.get_type() == "STATUSTEXT"]
    c.send(mavlink.MAVLink_log_request_end_message(1, 1))
    c.step(1)
    c.received.clear()
    c.step(20)
    assert [m for m in c.received if m.get_type() == "LOG_DATA"] == []


def test_erase_deletes_every_log():
    c, store = vehicle(2)
    c.send(mavlink.MAVLink_log_erase_message(1, 1))
    c.step(2)
    assert store.logs() == []
    (e,) = entries(c)
    assert e.num_logs == 0


def test_a_flood_of_log_erase_erases_once_until_something_is_logged_again():
    c, store = vehicle(1)
    c.fw.params.set("LOG_DISARMED", 1)
    c.run(0.5)                                          # logging disarmed: a log is open
    erased = []
    real = store.erase
    store.erase = lambda: erased.append(1) or real()
    for _ in range(50):
        c.send(mavlink.MAVLink_log_erase_message(1, 1))
    c.step(2)
    assert len(erased) == 1 and len(store.logs()) == 1 and c.fw.logger.open   # one fresh log, as after one erase
    c.run(0.5)                                          # records again: the next erase erases
    c.send(mavlink.MAVLink_log_erase_message(1, 1))
    c.step(2)
    assert len(erased) == 2
