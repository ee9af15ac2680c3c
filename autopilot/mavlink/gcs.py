"""The ground-station side of the firmware: channels, dispatch, streams, queued output.

``receive()`` (task ``gcs_receive``) decodes what every link delivered and
hands each message addressed to us to the handler named after it;
``send()`` (task ``gcs_send``) emits the heartbeat a mode change or an arming
sends at once, the due stream messages built in Python, paced parameter lists
and queued status texts; the flight core packs every state-only message of the
streams and the 1 Hz heartbeat (:mod:`autopilot.mavlink.streamed`).
"""

from __future__ import annotations

import logging
from collections.abc import Callable
from typing import Any, TypeVar

from autopilot.hal import Link
from autopilot.interfaces import Vehicle
from autopilot.mavlink import (
    adsb,
    commands,
    follow,
    ftp,
    heartbeat,
    log_transfer,
    missions,
    parameters,
    points,
    rc_input,
    setpoints,
    signing,
    stream_requests,
    streamed,
    streams,
    telemetry,
    terrain,
    timesync,
)
from autopilot.mavlink.channel import Channel
from autopilot.mavlink.codec import COMPONENT_ID, Message, mavlink
from autopilot.mavlink.context import Context
from autopilot.mavlink.streamed import NEVER_US
from autopilot.params import ParamReader, Subscription
from autopilot.ratelimit import TokenBucket
from autopilot.severity import SEV_ERROR

#: message type -> handler, gathered from the microservice modules
HANDLERS = {}
for _module in (heartbeat, parameters, commands, setpoints, stream_requests, timesync, ftp, missions, points,
                rc_input, signing, terrain, log_transfer, follow, adsb):
    HANDLERS.update(_module.HANDLERS)

#: the microservices' states, one of each for all channels (Context.gcs.service gives a handler its own)
SERVICE_STATES: tuple[type, ...] = (commands.ExecutedCommands, setpoints.SetpointTexts, missions.Uploads,
                                    ftp.FtpServer, log_transfer.LogTransfer)
S = TypeVar("S")

log = logging.getLogger("xquad.gcs")

#: the messages that only move a target or refresh an input: the firmware takes them between the flight core's
#: runs without a round of its tasks (WakeTable.take_inputs), then plans anew
INPUT_MESSAGES = frozenset(int(getattr(mavlink, f"MAVLINK_MSG_ID_{name}")) for name in (
    "SET_POSITION_TARGET_LOCAL_NED", "SET_POSITION_TARGET_GLOBAL_INT", "SET_ATTITUDE_TARGET",
    "RC_CHANNELS_OVERRIDE", "MANUAL_CONTROL", "HEARTBEAT"))
SETUP_SIGNING = mavlink.MAVLINK_MSG_ID_SETUP_SIGNING
#: messages ArduPilot's accept_packet takes from any system even with SYSID_ENFORCE (radios report on links)
ENFORCE_EXEMPT = (mavlink.MAVLINK_MSG_ID_RADIO_STATUS, mavlink.MAVLINK_MSG_ID_RADIO)
TEXTS_PER_S, TEXT_BURST = 20.0, 30   # STATUSTEXTs a second of simulated time, and saved up (ArduPilot queues 30)
MAX_PEERS = 64               # systems/components remembered per channel
PARAMS_PER_TICK = 2          # parameter-list pacing per channel per loop tick (800/s of simulated time)


class GCS:
    def __init__(self, fw: Vehicle):
        self.fw = fw
        self.channels: list[Channel] = []
        self._heartbeat_now = False              # the firmware's own heartbeat at once (the 1 Hz one: the core's)
        self._sent_us = -1                       # the loop period the timed sends last ran in [us]
        self._texts: list[tuple[int, str]] = []
        self._text_id = 0
        self.build_errors = 0
        self.failed_messages: set[int] = set()   # ids of the telemetry messages whose building raised
        self.internal_errors = 0              # messages refused because handling them raised (a bug, logged)
        self.text_budget = TokenBucket(TEXTS_PER_S, TEXT_BURST)     # STATUSTEXTs on the links
        self.texts_dropped = 0
        # each microservice's state for all channels, of the class the service module defines
        self._services: dict[type, object] = {cls: cls() for cls in SERVICE_STATES}
        self.mission_uploads = self.service(missions.Uploads)
        self.log_transfer = self.service(log_transfer.LogTransfer)
        self.signing = signing.Signing()
        self._signing_key: bytes | None = None   # the key the encoders were last configured with
        self._stream_defaults: list[dict[int, int]] = []   # per SRn_ channel: message id -> interval [us]
        self.tables = streamed.StreamTables()    # the streamed telemetry the flight core packs, every channel's
        self._pack_due: Callable[..., bool] = streamed.pack_due   # (compiled once the flight core is)

    def service(self, kind: type[S]) -> S:
        """The state of the microservice whose class is ``kind`` (one of :data:`SERVICE_STATES`)."""
        state = self._services[kind]
        assert isinstance(state, kind)
        return state

    # --- links ------------------------------------------------------------------
    def param_subscriptions(self) -> list[Subscription]:
        """What the link layer reconfigures when its parameters change: the SRn_* stream rates."""
        return [self.fw.params.subscribe(self._apply_stream_rates)]

    def _apply_stream_rates(self, params: ParamReader) -> None:
        """SRn_* (n = channel index, the last for every later channel): a change reaches the streams of its
        channels at once, only the messages of the groups whose rate changed."""
        self._stream_defaults = [streams.default_intervals(params, n) for n in range(streams.SR_CHANNELS)]
        for ch in self.channels:
            ch.streams.set_defaults(self._channel_defaults(ch.index), self.fw.time_us)

    def _channel_defaults(self, index: int) -> dict[int, int]:
        if not self._stream_defaults:
            return streams.default_intervals(self.fw.params, index)
        return self._stream_defaults[min(index, streams.SR_CHANNELS - 1)]

    def add_link(self, link: Link) -> Channel:
        index = len(self.channels)
        ch = Channel(index, link, self.fw.sysid, self._channel_defaults(index), self.fw.time_us, self.tables)
        self.signing.configure(ch.encoder, ch.index)
        self.channels.append(ch)
        return ch

    def remove_link(self, link: Link) -> None:
        """Forget the channel of a link that has gone (a closed TCP connection), and its uploads."""
        for ch in self.channels:
            if ch.link is link:
                self.tables.close(ch.row)
        self.channels = [ch for ch in self.channels if ch.link is not link]
        if self.log_transfer.channel is not None and self.log_transfer.channel.link is link:
            self.log_transfer.end()
        for mtype, up in list(self.mission_uploads.items()):
            if up.channel.link is link:
                del self.mission_uploads[mtype]

    # --- output helpers used by the firmware --------------------------------------
    def statustext(self, severity: int, text: str) -> None:
        """Queue a STATUSTEXT for every link; past the text budget (a flood of refused commands) it is
        dropped and counted, so a sender cannot make the vehicle amplify its flood onto every link."""
        if self.text_budget.take(self.fw.time_us):
            self._texts.append((severity, text))
        else:
            self.texts_dropped += 1

    def heartbeat_now(self) -> None:
        self._heartbeat_now = True

    def mission_item_reached(self, seq: int) -> None:
        self.broadcast(mavlink.MAVLink_mission_item_reached_message(seq))
        self.mission_current_now()

    def mission_current_now(self) -> None:
        self.broadcast(telemetry.msg_MISSION_CURRENT(self.fw))

    def broadcast(self, msg: Message) -> None:
        for ch in self.channels:
            ch.send(msg)

    # --- the streamed telemetry the flight core packs ----------------------------------------------------------
    def use_compiled(self, functions: dict[str, Any]) -> None:
        """Pack with the flight core's compiled :func:`streamed.pack_due` (the same bytes)."""
        self._pack_due = functions["pack_due"]

    def core_arguments(self) -> tuple[Any, ...]:
        """What the flight core packs the streamed telemetry with (after :meth:`prepare_streamed`)."""
        t = self.tables
        sc = t.scratch
        return (t.view, t.chan, t.sched, t.buf, t.ends, t.times, t.messages, t.fields, t.values, t.built, sc.f32,
                sc.b32, sc.f64, sc.b64)

    def prepare_streamed(self) -> None:
        """Before the flight core packs: the firmware's state it reads, each channel's sequence number and
        whether it signs (nothing to do without a channel)."""
        if not self.channels:
            return
        t = self.tables
        streamed.sync_view(self.fw, t.view)
        chan = t.chan
        for ch in self.channels:
            chan[ch.row, streamed.CH_SEQ] = ch.encoder.seq
            chan[ch.row, streamed.CH_SIGNED] = 1 if ch.encoder.signing.sign_outgoing else 0

    def pack_streamed(self) -> None:
        """The streamed telemetry of the firmware's current loop period, packed here (a period the firmware runs
        through its objects, or a motor test's) and sent."""
        if not self.channels:
            return
        chan = self.tables.chan
        now = self.fw.time_us
        if not any(chan[ch.row, streamed.CH_EARLIEST] <= now for ch in self.channels):
            return                                    # (nothing due on any channel)
        self.prepare_streamed()
        fast = self.fw.fast
        args = self.core_arguments()
        self._pack_due(self.fw.time_us, fast.f, fast.g, *args)
        self.collect_streamed()

    def collect_streamed(self) -> None:
        """The frames the flight core packed, to their links (signed on a signed link), in order after what
        the firmware wrote before them; the channels' sequence numbers taken back."""
        t = self.tables
        chan = t.chan
        for ch in self.channels:
            enc = ch.encoder
            enc.seq = int(chan[ch.row, streamed.CH_SEQ])
            data, ends, times = t.frames(ch.row)
            if not ends:
                continue
            if chan[ch.row, streamed.CH_SIGNED]:
                data = self.signing.sign_frames(enc, data, ends, times, self.fw.unix_epoch_us)
            ch.link.write_frames(data, ends, times)

    # --- tasks ------------------------------------------------------------------
    def input_pending(self) -> bool:
        """Some channel holds input the firmware has not read."""
        return any(ch.input_pending() for ch in self.channels)

    def receive(self, only: frozenset[int] | None = None) -> bool:
        """Decode and handle what the links delivered (each channel within its budget); with ``only``, as
        long as each channel's next message is one of those ids.  True when no input is left."""
        sign = self.signing
        for ch in self.channels:
            if not ch.input_pending():
                continue                                 # nothing arrived: no decoder work this tick
            for msg, frame in ch.messages(only=only):
                if not sign.accept(msg, frame, ch.link.signing_exempt):
                    ch.rejected_in += 1
                    continue
                if msg.get_msgId() != SETUP_SIGNING:       # the secret key never reaches a log
                    ch.link.accepted(frame)
                self.dispatch(ch, msg)
        left = self.input_pending()
        if self._texts and not (only is not None and left):
            self._flush_texts()               # (with input left for the round, its texts go with the round's)
        return not left

    def dispatch(self, ch: Channel, msg: Message) -> list[Message]:
        """Handle one decoded message; returns (and sends on ``ch``) the replies."""
        fw = self.fw
        src = (msg.get_srcSystem(), msg.get_srcComponent())
        if src[0] == fw.sysid and src[1] == COMPONENT_ID:
            return []                                   # our own echo
        if fw.params["SYSID_ENFORCE"] and src[0] not in (fw.sysid, fw.params["SYSID_MYGCS"]) \
                and msg.get_msgId() not in ENFORCE_EXEMPT:
            ch.rejected_in += 1
            return []                                   # ArduPilot's accept_packet with SYSID_ENFORCE
        if len(ch.peers) < MAX_PEERS or src in ch.peers:
            ch.peers[src] = fw.time_us
        ts = getattr(msg, "target_system", 0)
        tc = getattr(msg, "target_component", 0)
        if ts not in (0, fw.sysid) or tc not in (0, COMPONENT_ID):
            return []                                   # for someone else
        handler = HANDLERS.get(msg.get_type())
        if handler is None:
            return []
        # The error boundary: the handler runs and every reply is packed (a field that does not fit its type
        # raises here, not in the loop) before anything is written; an internal error refuses this message.
        try:
            replies = handler(Context(fw, self, ch), msg) or []
            packets = [ch.pack(r) for r in replies]
        except Exception as exc:  # noqa: BLE001 - counted, logged with its traceback, answered
            replies = self._internal_error(ch, msg, exc)
            packets = [ch.pack(r) for r in replies]
        for p in packets:
            ch.write(p)
        return replies

    def _internal_error(self, ch: Channel, msg: Message, exc: Exception) -> list[Message]:
        """An exception while handling ``msg``: count it, log it, refuse the message (COMMAND_ACK FAILED for
        a command, a STATUSTEXT otherwise).  Nothing the handler changed before it raised is undone, which
        is why handlers validate every field before they change anything."""
        self.internal_errors += 1
        name = msg.get_type()
        log.warning("internal error handling %s: %s: %s", name, type(exc).__name__, exc,
                    exc_info=log.isEnabledFor(logging.DEBUG))
        self.fw.statustext(SEV_ERROR, f"{name}: internal error ({type(exc).__name__})")
        if name in ("COMMAND_LONG", "COMMAND_INT"):
            return [mavlink.MAVLink_command_ack_message(msg.command, mavlink.MAV_RESULT_FAILED, 0, 0,
                                                        msg.get_srcSystem(), msg.get_srcComponent())]
        return []

    def _flush_texts(self) -> None:
        texts, self._texts = self._texts, []
        for severity, text in texts:
            self._text_id = self._text_id % 65535 + 1
            for msg in telemetry.msg_STATUSTEXT(severity, text, self._text_id):
                self.broadcast(msg)

    def begin_period(self) -> None:
        """A loop period the firmware runs in Python begins: what it signs from now on is signed at least at
        this period's real-time clock (replies in gcs_receive as telemetry in gcs_send)."""
        if self.signing.key is not None or self._signing_key is not None:
            self._update_signing()

    def _update_signing(self) -> None:
        """Sign what each channel sends with the current key and timestamp (nothing when signing is off)."""
        sign, fw = self.signing, self.fw
        if sign.key is None and self._signing_key is None:
            return
        if fw.unix_epoch_us:
            sign.advance(fw.unix_epoch_us + fw.time_us)
        for ch in self.channels:
            sign.note_sent(ch.encoder)
        for ch in self.channels:
            sign.configure(ch.encoder, ch.index)
        self._signing_key = sign.key
        if sign.save_due(fw.time_us):
            fw.save_signing_key()

    def wake_us(self) -> int:
        """Until when [us of simulated time] receive() and send() would do nothing: no input waiting, nothing
        queued or in progress, no Python-built stream message due (0: they have work now).  The loop periods
        before it may run in the compiled flight core without the GCS tasks."""
        sign = self.signing
        if (self._texts or self._heartbeat_now or self.mission_uploads or self.log_transfer.channel is not None
                or sign.key != self._signing_key):
            return 0
        until = NEVER_US                          # (the heartbeat is packed with the streamed telemetry)
        if sign.key is not None and sign.next_save_us < until:
            until = sign.next_save_us                 # (the signing timestamp saved every 30 s)
        for ch in self.channels:
            if ch.param_queue or ch.link.pending() or ch.decoder.buffered:
                return 0
            due = ch.streams.next_due_us
            if due < until:
                until = due
        prearm = self._prearm_due_us()
        return prearm if prearm < until else until

    def _prearm_due_us(self) -> int:
        """Disarmed, SYS_STATUS's PREARM bit is the pre-arm checks' answer at the message's period, and they read
        what the flight core moves (the estimate's lean, the battery): the next SYS_STATUS a channel has due
        after the period the timed sends last ran in, whose round refreshes the firmware's view before the
        core packs it (:func:`autopilot.mavlink.streamed.sync_view`).  Armed, none: the bit is set."""
        if self.fw.armed or not self.channels:
            return NEVER_US
        m, sched, sent = streamed.SYS_STATUS, self.tables.sched, self._sent_us
        until = NEVER_US
        for ch in self.channels:
            interval = int(sched[ch.row, streamed.SC_INTERVAL, m])
            if interval > 0:
                due = int(sched[ch.row, streamed.SC_NEXT, m])
                if due <= sent:
                    due = streamed.next_due(due, interval, sent)
                if due < until:
                    until = due
        return until

    def send(self) -> None:
        fw = self.fw
        now = fw.time_us
        self._sent_us = now
        self._update_signing()
        if self._texts:
            self._flush_texts()
        if self._heartbeat_now:                   # (a mode change, an arming: at once; one due now is this one)
            self.broadcast(telemetry.msg_HEARTBEAT(fw))
            for ch in self.channels:
                self.tables.heartbeat_sent(ch.row, now)
            self._heartbeat_now = False
        if self.mission_uploads:
            missions.update(fw, self.mission_uploads)
        builders = telemetry.BUILDERS
        built: dict[int, tuple[Message, bytes | None]] = {}                  # a message due on several channels this tick is built and packed once
        for ch in self.channels:
            due = ch.streams.due(now)
            for msgid in due:
                try:
                    if msgid in built:
                        msg, packet = built[msgid]
                        if msg is not None and packet is not None:
                            ch.write(ch.pack_as(msg, packet))
                    else:
                        msg = builders[msgid](fw)
                        packet = None
                        if msg is not None:          # None: nothing to say now (FENCE_STATUS, fence disabled)
                            packet = ch.pack(msg)
                            ch.write(packet)
                        built[msgid] = (msg, packet)
                except Exception as exc:  # noqa: BLE001 - a faulty message must never stop the vehicle
                    self.build_errors += 1
                    if self.build_errors <= 10 or self.build_errors % 1000 == 0:    # a bug, not a flood of logs
                        log.warning("telemetry message %d failed (%d so far): %s: %s", msgid, self.build_errors,
                                    type(exc).__name__, exc, exc_info=log.isEnabledFor(logging.DEBUG))
                    if msgid not in self.failed_messages:         # each failing message said once
                        self.failed_messages.add(msgid)
                        fw.statustext(SEV_ERROR, f"telemetry message {msgid} failed: {type(exc).__name__}")
            if ch.param_queue:
                parameters.send_queued(fw, ch, PARAMS_PER_TICK)
        if self.log_transfer.channel is not None:
            log_transfer.send_pending(fw, self.log_transfer)

