"""MAVLink FTP, as ArduPilot's GCS_FTP serves it: the @PARAM and @MISSION virtual filesystems.

Read-only: OpenFileRO, ReadFile, BurstReadFile, ListDirectory (``/``, as ArduPilot SITL lists it, and
``@PARAM``),
TerminateSession and ResetSessions.  ``@PARAM/param.pck`` is AP_Filesystem_Param's
packed parameter list (libraries/AP_Filesystem/README.md): a header (magic
0x671b, parameters in the file, parameters in all), then per parameter a type
nibble, the number of name bytes shared with the previous name and the length
of the rest minus one, the rest of the name and the value; zero padding keeps
every parameter inside one read block, so every read of a session must have the
size of the first (a read of another size fails).  ``?start=N&count=M`` selects
a range (other query keys, such as ``withdefaults``, are ignored: the file then
has no defaults, which clients accept).  One session at a time, numbered by the
client as ArduPilot takes it (reopening in the same session closes the old
file); a session idle for SESSION_IDLE_US may be taken over.  Any other path or
operation is refused with ArduPilot's error codes.

``@MISSION/mission.dat``, ``fence.dat`` and ``rally.dat`` are AP_Filesystem_Mission's files, read-only
here: a header (magic 0x763d, mission type, options, start, item count; uint16 each) then every item as a
packed MISSION_ITEM_INT payload (38 bytes; the mission's item 0 is home), taken when the file is opened.
Their size at open is 1 MiB, as AP_Filesystem_Mission's stat says: a client reads to the EOF error.
"""

from __future__ import annotations

import struct
from dataclasses import dataclass

from autopilot.geo import Location
from autopilot.interfaces import Vehicle
from autopilot.mavlink.codec import Message, mavlink
from autopilot.mavlink.context import Context
from autopilot.mavlink.missions import download_count, item_at
from autopilot.params import ParameterRegistry

OP_TERMINATE, OP_RESET, OP_LIST, OP_OPEN_RO, OP_READ, OP_BURST_READ = 1, 2, 3, 4, 5, 15
OP_ACK, OP_NAK = 128, 129
ERR_FAIL, ERR_INVALID_SESSION, ERR_NO_SESSIONS, ERR_EOF, ERR_UNKNOWN_COMMAND, ERR_FILE_NOT_FOUND = 1, 4, 5, 6, 7, 10
_HEADER = struct.Struct("<HBBBBBBI")
HEADER_LEN = _HEADER.size          # 12
MAX_DATA = 239                     # payload bytes after the header
PARAM_FILE = "@PARAM/param.pck"
PARAM_MAGIC = 0x671B
SESSION_IDLE_US = 3_000_000
#: a request's header fields: seq, session, opcode, size, req_opcode, burst_complete, padding, offset
FtpRequest = tuple[int, int, int, int, int, int, int, int]
BURST_PACKETS = 8                  # per BurstReadFile request; the client asks on (a request is never amplified more)
#: registry type -> (AP_Param type of param.pck, struct format)
MISSION_FILES = {"@MISSION/mission.dat": 0, "@MISSION/fence.dat": 1, "@MISSION/rally.dat": 2}
MISSION_MAGIC = 0x763D
MISSION_STAT_SIZE = 1024 * 1024            # AP_Filesystem_Mission::stat's fixed size
_PLAN_HEADER = struct.Struct("<HHHHH")
_PLAN_ITEM = struct.Struct("<ffffiifHHBBBBBB")     # mavlink_mission_item_int_t, wire order (38 bytes)
#: one parameter as param.pck carries it: (name, registry type, value)
ParamEntry = tuple[str, str, float | int]
#: (parameter version, first index, count): which parameters a listing holds
Listing = tuple[int, int, int]
PCK_TYPES = {"INT8": (1, "<b"), "INT16": (2, "<h"), "INT32": (3, "<i"), "REAL32": (4, "<f")}


def pack_params(entries: list[ParamEntry], total: int, block: int) -> bytes:
    """param.pck of ``entries`` ((name, registry type, value) in order) for reads of ``block`` bytes."""
    out = bytearray(struct.pack("<HHH", PARAM_MAGIC, len(entries), total))
    last = b""
    for name, ptype, value in entries:
        code, fmt = PCK_TYPES[ptype]
        raw = name.encode("ascii")
        common = 0
        while common < min(len(raw) - 1, len(last), 15) and raw[common] == last[common]:
            common += 1
        rest = raw[common:]
        record = bytes([code, common | ((len(rest) - 1) << 4)]) + rest + struct.pack(fmt, value)
        room = block - len(out) % block
        if len(record) > room:
            out.extend(b"\0" * room)              # never split a parameter across two read blocks
        out.extend(record)
        last = raw
    return bytes(out)


def pack_plan(fw: Vehicle, mission_type: int) -> bytes:
    """AP_Filesystem_Mission's file of one stored plan, as it is now."""
    count = download_count(fw, mission_type)
    out = bytearray(_PLAN_HEADER.pack(MISSION_MAGIC, mission_type, 0, 0, count))
    for seq in range(count):
        i = item_at(fw, mission_type, seq)
        assert i is not None, "a plan item within the count"
        out += _PLAN_ITEM.pack(i.param1, i.param2, i.param3, i.param4, i.x, i.y, i.z, i.seq, i.command, 0, 0,
                               i.frame, 0, i.autocontinue, mission_type)
    return bytes(out)


@dataclass
class Session:
    sid: int
    listing: Listing                # (parameter version, start, count): which parameters, as they were at open
    entries: list[ParamEntry]       # those parameters: (name, type, value)
    total: int                      # how many parameters the vehicle has
    block: int = 0                  # the read size, fixed by the first read (0: none yet)
    last_us: int = 0
    fixed: bytes | None = None      # a file taken whole at open (@MISSION), any read size


class FtpServer:
    """The FTP state of the vehicle (one per GCS: ArduPilot keeps one FTP server for all links).

    Captures and packed files are kept by parameter version, range and block size: a client
    reopening, or a flood of opens, costs a dictionary lookup, not a repack of every parameter."""

    CACHE_ENTRIES = 8

    def __init__(self) -> None:
        self.session: Session | None = None
        self._captures: dict[Listing, tuple[list[ParamEntry], int]] = {}
        self._packed: dict[tuple[int, int, int, int], bytes] = {}
        self._plans: dict[tuple[int, int, Location], bytes] = {}

    def plan(self, fw: Vehicle, mission_type: int) -> bytes:
        """:func:`pack_plan`, kept while the stored plans and home are unchanged (a flood of opens of
        ``@MISSION/mission.dat`` costs a lookup, not a repack of every item)."""
        key = (fw.missions.version, mission_type, fw.home)
        data = self._plans.get(key)
        if data is None:
            if len(self._plans) >= self.CACHE_ENTRIES:
                self._plans.clear()
            data = self._plans[key] = pack_plan(fw, mission_type)
        return data

    def capture(self, params: ParameterRegistry, start: int, count: int) -> tuple[Listing, list[ParamEntry], int]:
        """Parameters start..start+count as they are now: (key, (name, type, value) list, total count)."""
        listing = (params.version, start, count)
        capture = self._captures.get(listing)
        if capture is None:
            if len(self._captures) >= self.CACHE_ENTRIES:
                self._captures.clear()
            names = params.names()
            capture = self._captures[listing] = (
                [(n, params.spec(n).type, params[n]) for n in names[start:start + count]], len(names))
        return listing, capture[0], capture[1]

    def packed(self, listing: Listing, entries: list[ParamEntry], total: int, block: int) -> bytes:
        """param.pck of a capture for reads of ``block`` bytes."""
        key = (*listing, block)
        data = self._packed.get(key)
        if data is None:
            if len(self._packed) >= self.CACHE_ENTRIES:
                self._packed.clear()
            data = self._packed[key] = pack_params(entries, total, block)
        return data

    def content(self, s: Session, block: int) -> bytes | None:
        """The file of session ``s`` for reads of ``block`` bytes; None when its reads change size."""
        if s.fixed is not None:
            return s.fixed
        if s.block == 0:
            s.block = block
        elif block != s.block:
            return None
        return self.packed(s.listing, s.entries, s.total, block)


def _parse_query(path: str) -> tuple[str, dict[str, str]]:
    base, _, query = path.partition("?")
    args = {}
    for part in query.split("&") if query else ():
        key, _, value = part.partition("=")
        args[key] = value
    return base, args


def _reply(request: FtpRequest, opcode: int, data: bytes = b"", session: int | None = None, offset: int | None = None,
           burst_complete: int = 0) -> list[int]:
    seq, req_session, req_opcode, _size, _r, _b, _p, req_offset = request
    header = _HEADER.pack((seq + 1) & 0xFFFF, req_session if session is None else session, opcode, len(data),
                          req_opcode, burst_complete, 0, req_offset if offset is None else offset)
    return list(header + data) + [0] * (MAX_DATA - len(data))


def _nak(request: FtpRequest, error: int) -> list[int]:
    return _reply(request, OP_NAK, bytes([error]))


def _open(ctx: Context, server: FtpServer, request: FtpRequest, path: str) -> list[int]:
    base, args = _parse_query(path)
    if base != PARAM_FILE and base not in MISSION_FILES:
        return _nak(request, ERR_FILE_NOT_FOUND)
    now = ctx.fw.time_us
    s = server.session
    sid = request[1]                                   # the client names the session, as GCS_FTP takes it
    if s is not None and s.sid != sid and now - s.last_us < SESSION_IDLE_US:
        return _nak(request, ERR_NO_SESSIONS)
    if base in MISSION_FILES:
        server.session = Session(sid, (0, 0, 0), [], 0, last_us=now, fixed=server.plan(ctx.fw, MISSION_FILES[base]))
        return _reply(request, OP_ACK, struct.pack("<I", MISSION_STAT_SIZE), session=sid, offset=0)
    params = ctx.fw.params
    names = params.names()
    try:
        start = int(args.get("start", 0))
        count = int(args.get("count", len(names)))
    except ValueError:
        return _nak(request, ERR_FAIL)
    if start < 0 or count < 0:
        return _nak(request, ERR_FAIL)
    capture = server.capture(params, start, count)
    server.session = Session(sid, *capture, last_us=now)
    size = len(server.packed(*capture, MAX_DATA))      # the size of full-size reads; the first read decides
    return _reply(request, OP_ACK, struct.pack("<I", size), session=sid, offset=0)


def _session_for(server: FtpServer, request: FtpRequest, now: int) -> Session | None:
    s = server.session
    if s is None or s.sid != request[1]:
        return None
    s.last_us = now
    return s


def _read(server: FtpServer, request: FtpRequest, now: int, burst: bool) -> list[list[int]]:
    s = _session_for(server, request, now)
    if s is None:
        return [_nak(request, ERR_INVALID_SESSION)]
    size = request[3] or MAX_DATA
    if not 0 < size <= MAX_DATA:
        return [_nak(request, ERR_FAIL)]
    data = server.content(s, size)
    if data is None:
        return [_nak(request, ERR_FAIL)]           # AP_Filesystem_Param: every read the size of the first
    offset = request[7]
    if offset >= len(data):
        return [_nak(request, ERR_EOF)]
    if not burst:
        return [_reply(request, OP_ACK, data[offset:offset + size])]
    out: list[list[int]] = []
    while offset < len(data) and len(out) < BURST_PACKETS:
        chunk = data[offset:offset + size]
        last = offset + size >= len(data) or len(out) == BURST_PACKETS - 1
        out.append(_reply(request, OP_ACK, chunk, offset=offset, burst_complete=int(last)))
        offset += size
    return out


#: ``list /`` of ArduPilot SITL (asked of the binary): its working folder's entries and the virtual folders;
#: the folders list as empty here (their files -- @SYS's task lists, @ROMFS's scripts -- are not emulated)
ROOT_ENTRIES = ("D.", "D..", "Dterrain", "D@ROMFS", "D@SYS")
EMPTY_FOLDERS = ("terrain", "@ROMFS", "@SYS")


def _list(server: FtpServer, request: FtpRequest, path: str, ctx: Context) -> list[int]:
    folder = path.strip("/")
    if folder == "@PARAM":
        params = ctx.fw.params
        size = len(server.packed(*server.capture(params, 0, len(params.names())), MAX_DATA))
        entries: tuple[str, ...] = (f"F{PARAM_FILE.split('/')[1]}\t{size}",)
    elif path.startswith("/") and folder == "":
        entries = ROOT_ENTRIES
    elif folder in EMPTY_FOLDERS:
        entries = ("D.", "D..")
    else:
        return _nak(request, ERR_FILE_NOT_FOUND)
    # as GCS_FTP's list: the entries from the offset (an entry index), as many as fit, each NUL-terminated
    data = b""
    for entry in entries[request[7]:]:
        raw = entry.encode("ascii") + b"\0"
        if len(data) + len(raw) > MAX_DATA:
            break
        data += raw
    if not data:
        return _nak(request, ERR_EOF)
    return _reply(request, OP_ACK, data)


def handle_FILE_TRANSFER_PROTOCOL(ctx: Context, msg: Message) -> list[Message]:
    if msg.target_network != 0:
        return []
    payload = bytes(msg.payload).ljust(HEADER_LEN, b"\0")
    request = _HEADER.unpack_from(payload)
    opcode, size = request[2], request[3]
    data = payload[HEADER_LEN:HEADER_LEN + min(size, MAX_DATA)]
    server = ctx.gcs.service(FtpServer)
    sender = (msg.get_srcSystem(), msg.get_srcComponent())
    now = ctx.fw.time_us
    if opcode == OP_OPEN_RO:
        replies = [_open(ctx, server, request, data.split(b"\0")[0].decode("ascii", "replace"))]
    elif opcode in (OP_READ, OP_BURST_READ):
        replies = _read(server, request, now, burst=opcode == OP_BURST_READ)
    elif opcode == OP_TERMINATE:
        if _session_for(server, request, now) is None:
            replies = [_nak(request, ERR_INVALID_SESSION)]
        else:
            server.session = None
            replies = [_reply(request, OP_ACK)]
    elif opcode == OP_RESET:
        server.session = None
        replies = [_reply(request, OP_ACK)]
    elif opcode == OP_LIST:
        replies = [_list(server, request, data.split(b"\0")[0].decode("ascii", "replace"), ctx)]
    elif opcode in (6, 7, 8, 9, 10, 11, 12, 13):   # create, write, remove, mkdir, rmdir, open-write, truncate, rename
        replies = [_nak(request, ERR_FAIL)]         # nothing here is writable
    else:
        replies = [_nak(request, ERR_UNKNOWN_COMMAND)]
    return [mavlink.MAVLink_file_transfer_protocol_message(0, sender[0], sender[1], r) for r in replies]


HANDLERS = {"FILE_TRANSFER_PROTOCOL": handle_FILE_TRANSFER_PROTOCOL}
