"""``xquad-sitl``: run the emulated ArduCopter-like vehicle over MAVLink/UDP."""

from __future__ import annotations

import argparse
import logging
import math
import signal
import sys
from pathlib import Path

from autopilot.params import ParameterError
from sitl.app.console import NORMAL, QUIET, VERBOSE, Console
from sitl.app.emulator import DEFAULT_HOME, Emulator, EmulatorConfig
from sitl.app.swarm import EmulatorSwarm, line_offsets, read_swarm_file, swarm_configs
from sitl.link.network import EndpointError, parse_endpoint, parse_tcp_endpoint
from sitl.link.storage import signing_key_from_text
from sitl.world.airframe import AirframeError


def _home(text: str) -> tuple[float, float, float, float]:
    parts = text.split(",")
    if len(parts) != 4:
        raise argparse.ArgumentTypeError("expected LAT,LON,ALT,HDG (degrees, degrees, metres AMSL, degrees)")
    try:
        lat, lon, alt, hdg = (float(p) for p in parts)
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r}: LAT,LON,ALT,HDG must be numbers") from None
    if not (-90 <= lat <= 90 and -180 <= lon <= 180 and -1000 <= alt <= 100000 and -360 <= hdg <= 360):
        raise argparse.ArgumentTypeError(f"{text!r}: out of range (lat -90..90, lon -180..180, alt, hdg -360..360)")
    return lat, lon, alt, hdg


def _speedup(text: str) -> float | None:
    if text.strip().lower() == "max":
        return None
    return _positive(text)


def _positive(text: str) -> float:
    try:
        v = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r} is not a number") from None
    if not v > 0 or v != v or v == float("inf"):
        raise argparse.ArgumentTypeError(f"{text!r}: must be a positive number")
    return v


def _signing_key(value: str) -> bytes:
    """``--signing-key``: a file holding a key or passphrase, or the key or passphrase itself."""
    path = Path(value)
    if path.is_file():
        try:
            value = path.read_text(encoding="utf-8")
        except (OSError, UnicodeDecodeError) as exc:
            raise ValueError(f"--signing-key {path}: cannot read it as text: {exc}") from None
        if not value.strip():
            raise ValueError(f"--signing-key {path}: the file is empty")
    return signing_key_from_text(value)


class _DefaultsFormatter(argparse.HelpFormatter):
    """Appends "(default: X)" to an option's help unless the help already says its default or there is none."""

    def _get_help_string(self, action):
        text = action.help or ""
        d = action.default
        if "default" in text or d is None or d is False or d == [] or d == argparse.SUPPRESS \
                or not action.option_strings:
            return text
        return f"{text} (default: {action.default})"


def build_parser() -> argparse.ArgumentParser:
    ap = argparse.ArgumentParser(
        prog="xquad-sitl",
        description="MAVLink SITL emulator of an ArduCopter-like X-quadcopter.",
        formatter_class=_DefaultsFormatter)
    ap.add_argument("--speedup", type=_speedup, default=1.0, metavar="N",
                    help="pace simulated time at N x wall time; `max`: as fast as the machine goes (lockstep "
                         "unpaced; mind that clients' own timeouts then pass in wall time) (default: 1.0)")
    ap.add_argument("--home", type=_home, default=DEFAULT_HOME, metavar="LAT,LON,ALT,HDG",
                    help="home and EKF origin: latitude, longitude [deg], altitude AMSL [m], heading [deg] "
                         "(default: {}, ArduPilot's CMAC field)".format(",".join(str(v) for v in DEFAULT_HOME)))
    ap.add_argument("--airframe", default=None, metavar="FILE|NAME", help="airframe YAML file or shipped name (default: table1_x)")
    ap.add_argument("--params", default=None, metavar="FILE",
                    help="parameter defaults to use (YAML mapping or MAVProxy .parm); saved values still win")
    ap.add_argument("--sysid", type=int, default=None, metavar="ID", help="MAVLink system id (default: instance + 1)")
    ap.add_argument("--instance", type=int, default=0, metavar="N",
                    help="instance number N: telemetry to 14550+10N and 14540+N, TCP server on 5760+10N, "
                         "system id N+1, eeprom-N.parm")
    ap.add_argument("--out", action="append", default=None, metavar="udp:HOST:PORT",
                    help="send to a listening client (repeatable; default udp:127.0.0.1:14550+10N for ground "
                         "stations and udp:127.0.0.1:14540+N for MAVSDK, N the instance)")
    ap.add_argument("--in", dest="ins", action="append", default=[], metavar="udp:HOST:PORT",
                    help="listen here and answer whoever sends (repeatable)")
    ap.add_argument("--serve", action="append", default=None, metavar="tcp:HOST:PORT",
                    help="TCP server for any number of clients (repeatable; default tcp:127.0.0.1:5760, "
                         "shifted by the instance; --serve none disables it)")
    ap.add_argument("--workdir", default=".", metavar="DIR",
                    help="folder of the saved parameters (eeprom-N.parm), mission (mission-N.json) and the "
                         "vehicle's onboard DataFlash logs (logs/00000001.BIN ...), created if missing")
    ap.add_argument("--wipe", action="store_true", help="forget saved parameters and mission, start from defaults")
    ap.add_argument("--log", default=None, metavar="DIR",
                    help="folder of the flight logs, one .tlog (and one -truth.f64: --truth-log) per run "
                         "(default: --workdir)")
    ap.add_argument("--no-log", action="store_true",
                    help="write no .tlog or truth log (the onboard .BIN logs follow LOG_BACKEND_TYPE)")
    ap.add_argument("--truth-log", action=argparse.BooleanOptionalAction, default=None,
                    help="with the .tlog, write the ground-truth log (-truth.f64: the true state at every loop "
                         "period, 93 kB a simulated second): default on for one vehicle, off with --count N > 1 "
                         "(a hundred vehicles at 10x would write 93 MB a second)")
    ap.add_argument("--log-max-mb", type=_positive, default=1000.0, metavar="MB",
                    help="stop logging (the flight goes on) once a run's .tlog and truth log reach this size")
    ap.add_argument("--signing-key", default=None, metavar="KEY|FILE",
                    help="sign MAVLink 2 with this key from boot on and refuse unsigned messages: 64 hex digits "
                         "or a passphrase (hashed with SHA-256, as MAVProxy's `signing setup`), or a file "
                         "holding either (default: the key a SETUP_SIGNING stored in --workdir, if any)")
    ap.add_argument("--signing-exempt", action="append", default=[], metavar="udp:HOST:PORT|tcp:HOST:PORT",
                    help="an endpoint (as given to --out, --in or --serve) that takes unsigned messages even "
                         "with signing on, as ArduPilot's USB channel (repeatable; default: none)")
    ap.add_argument("--count", type=int, default=1, metavar="N",
                    help="run N vehicles (1..1020) in this one process and loop, instances --instance .. "
                         "--instance+N-1: each with system id instance+1 (past 255: instance%%255+1, each block of "
                         "255 on its own shared port 14550+instance//255), its TCP server on 5760+10*instance and "
                         "its own folder <workdir>/<instance>, all sending to one UDP port (see --swarm-outputs)")
    ap.add_argument("--swarm-outputs", choices=("shared", "instance"), default="shared",
                    help="with --count: `shared` sends every vehicle's telemetry to udp:127.0.0.1:14550 (or the "
                         "--out endpoints), each with its own system id; `instance` to each one's --instance "
                         "ports (14550+10N and 14540+N, instances 0..9)")
    place = ap.add_mutually_exclusive_group()
    place.add_argument("--auto-offset-line", default=None, metavar="BEARING,DISTANCE",
                       help="with --count: place the vehicles on a line from --home along BEARING [deg], DISTANCE [m] "
                            "apart (sim_vehicle.py's option; default: all at --home, as sim_vehicle)")
    place.add_argument("--swarm", default=None, metavar="FILE",
                       help="with --count: each vehicle's home offset from --home, sim_vehicle.py's swarminit.txt "
                            "(INSTANCE=EAST,NORTH,UP[,HEADING] per line, metres and degrees)")
    ap.add_argument("--seed", type=int, default=0, metavar="N",
                    help="seed of the simulated sensors' noise and the wind's gusts: the same seed, the same flight")
    talk = ap.add_mutually_exclusive_group()
    talk.add_argument("-q", "--quiet", action="store_true", help="print warnings and errors only")
    talk.add_argument("-v", "--verbose", action="store_true",
                      help="also print every STATUSTEXT the vehicle sends, and a status line every 5 s when "
                           "the output is not a terminal")
    ap.epilog = ("On a terminal a status line (mode, armed, altitude, position, achieved speed-up) refreshes "
                 "in place; `kill -USR1 <pid>` prints a status report (timing, achieved real-time factor, "
                 "vehicle state), as does stopping with Ctrl-C.")
    return ap


def _offset_line(text: str) -> tuple[float, float]:
    parts = text.split(",")
    try:
        bearing, distance = (float(p) for p in parts)
    except ValueError:
        raise ValueError(f"--auto-offset-line {text!r}: expected BEARING,DISTANCE (degrees, metres)") from None
    if not (math.isfinite(bearing) and math.isfinite(distance) and 0.0 <= distance <= 10000.0):
        raise ValueError(f"--auto-offset-line {text!r}: the distance must be 0..10000 m, both numbers finite")
    return bearing, distance


def _build_swarm(args, config: EmulatorConfig, console: Console) -> EmulatorSwarm:
    """``--count N``: the swarm's vehicles (sitl.app.swarm), placed as --auto-offset-line or --swarm say."""
    instances = range(config.instance, config.instance + args.count)
    offsets = None
    if args.auto_offset_line is not None:
        offsets = line_offsets(instances, *_offset_line(args.auto_offset_line))
    elif args.swarm is not None:
        offsets = read_swarm_file(args.swarm)
    return EmulatorSwarm(swarm_configs(config, args.count, offsets, args.swarm_outputs), log=console.info,
                         warn=console.warning)


def _run_swarm(swarm: EmulatorSwarm, config: EmulatorConfig, console: Console) -> int:
    """Run the swarm until a signal, its vehicles' messages (each after its system id) through the console."""
    first, last = swarm[0], swarm[len(swarm) - 1]
    console.info(f"swarm of {len(swarm)} vehicles, system ids {first.firmware.sysid}..{last.firmware.sysid} "
                 f"({first.airframe.name}), speed-up {'max' if config.speedup is None else f'{config.speedup:g}x'}")
    for emu in swarm.emulators if len(swarm) <= 10 else (first, last):
        for text in emu.describe_endpoints():
            console.info(f"vehicle {emu.firmware.sysid}: MAVLink {text}")
    return _run_until_stopped(swarm, swarm.emulators, console, lambda e, text: f"[{e.firmware.sysid}] {text}")


def _run_until_stopped(runner, vehicles, console: Console, label) -> int:
    """Run ``runner`` (an Emulator or an EmulatorSwarm) until SIGINT or SIGTERM: the vehicles' STATUSTEXTs
    (``label(emulator, text)``) and the status line through the console, a report on SIGUSR1 and at the end."""
    report_requested = []
    signal.signal(signal.SIGINT, lambda signum, frame: runner.stop())
    signal.signal(signal.SIGTERM, lambda signum, frame: runner.stop())
    if hasattr(signal, "SIGUSR1"):
        signal.signal(signal.SIGUSR1, lambda signum, frame: report_requested.append(True))

    def monitor(_) -> None:
        for emu in vehicles:
            for time_us, severity, text in emu.new_events():
                console.vehicle_text(time_us, severity, label(emu, text))
        if report_requested:
            report_requested.clear()
            console.info(runner.report())
        if console.status_due():
            console.status(runner.status_line())

    try:
        runner.run(monitor=monitor)
    finally:
        runner.close()
        console.close()
    console.info(f"stopped after {runner.time_us / 1e6:.1f} s of simulated time")
    console.info(runner.report())
    return 0


#: options whose value may start with '-' (a southern latitude): argparse would take it for an option
_NEGATIVE_VALUES = ("--home",)


def _join_negative_values(argv: list[str]) -> list[str]:
    """``--home -35.36,149.16,584,353`` -> ``--home=-35.36,...``, as ArduPilot's sim_vehicle.py accepts."""
    out, i = [], 0
    while i < len(argv):
        if argv[i] in _NEGATIVE_VALUES and i + 1 < len(argv) and argv[i + 1].startswith("-"):
            out.append(f"{argv[i]}={argv[i + 1]}")
            i += 2
        else:
            out.append(argv[i])
            i += 1
    return out


def main(argv=None) -> int:
    ap = build_parser()
    args = ap.parse_args(_join_negative_values(list(sys.argv[1:] if argv is None else argv)))
    if args.sysid is not None and not 1 <= args.sysid <= 255:
        ap.error("--sysid must be 1..255")
    if not 0 <= args.instance <= 100:
        ap.error("--instance must be 0..100")
    console = Console(verbosity=QUIET if args.quiet else VERBOSE if args.verbose else NORMAL)
    # diagnostics (refused peers and connections, failed saves, internal errors: with their tracebacks
    # under --verbose) go to standard error beside the console's own warnings
    logging.basicConfig(level=logging.DEBUG if args.verbose else logging.WARNING,
                        format="xquad-sitl: %(levelname)s: %(name)s: %(message)s")
    logging.getLogger("pymavlink").setLevel(logging.WARNING)
    try:
        outs = None if args.out is None else [parse_endpoint(o, "--out") for o in args.out]
        ins = [parse_endpoint(i, "--in", listening=True) for i in args.ins]
        if args.serve is None:
            serves = None
        else:
            serves = [parse_tcp_endpoint(s, "--serve") for s in args.serve if s != "none"]
        config = EmulatorConfig(airframe=args.airframe, params_file=args.params, home=args.home, sysid=args.sysid,
                                instance=args.instance, outs=outs, ins=ins, serves=serves, speedup=args.speedup,
                                workdir=args.workdir, wipe=args.wipe,
                                log_dir=None if args.no_log else (args.log or args.workdir),
                                truth_log=args.count == 1 if args.truth_log is None else args.truth_log,
                                log_max_mb=args.log_max_mb,
                                signing_key=None if args.signing_key is None else _signing_key(args.signing_key),
                                signing_exempt=args.signing_exempt, seed=args.seed)
        swarm = None
        if args.count != 1 or args.auto_offset_line is not None or args.swarm is not None:
            swarm = _build_swarm(args, config, console)
        else:
            emu = Emulator(config, log=console.info, warn=console.warning)
    except (AirframeError, ParameterError, EndpointError, OSError, ValueError) as exc:
        console.error(str(exc))
        return 2
    if swarm is not None:
        return _run_swarm(swarm, config, console)

    fw = emu.firmware
    console.info(f"vehicle {fw.sysid} ({emu.airframe.name}, {emu.airframe.geometry}, {emu.airframe.fidelity}) at "
                 f"{config.home[0]:.6f},{config.home[1]:.6f},{config.home[2]:g} heading {config.home[3]:g}, "
                 f"speed-up {'max' if config.speedup is None else f'{config.speedup:g}x'}")
    for text in emu.describe_endpoints():
        console.info(f"MAVLink {text}")
    if emu.flight_log is not None:
        log = emu.flight_log
        console.info(f"logging to {log.tlog_path}" + (f" and {log.truth_path.name}" if log.truth_path else ""))
    return _run_until_stopped(emu, [emu], console, lambda e, text: text)


if __name__ == "__main__":
    sys.exit(main())
