"""MAVSDK-Python in both of its forms -- the classic gRPC API (mavsdk-grpc, with mavsdk_server) and the
native mavsdk 4.x package -- flying the emulator end to end over loopback UDP, as a user's script does."""

import asyncio
import math

import pytest
from emuproc import Emu, assert_clean_exit, free_tcp_port

from autopilot.params import ParameterRegistry

DEFAULT_RATE_P = ParameterRegistry.from_defaults()["ATC_RAT_RLL_P"]   # (the shipped gain)

TIMEOUT = 60.0


async def first(gen, pred=lambda v: True, timeout=TIMEOUT):
    async def inner():
        async for value in gen:
            if pred(value):
                return value
    return await asyncio.wait_for(inner(), timeout)


@pytest.fixture
def emulator(tmp_path):
    e = Emu(tmp_path, speedup=5)
    yield e
    assert_clean_exit(*e.stop())


# --- the classic gRPC API -------------------------------------------------------------------

def test_mavsdk_grpc_actions_offboard_params_and_telemetry(emulator):
    from mavsdk_grpc import System
    from mavsdk_grpc.offboard import PositionNedYaw, VelocityNedYaw

    async def fly():
        drone = System(port=free_tcp_port())
        await drone.connect(system_address=f"udpin://0.0.0.0:{emulator.port}")
        await first(drone.core.connection_state(), lambda s: s.is_connected)
        assert await first(drone.telemetry.health_all_ok(), lambda ok: ok)
        health = await first(drone.telemetry.health(), lambda h: h.is_armable and h.is_home_position_ok)
        assert health.is_global_position_ok and health.is_local_position_ok
        home = await first(drone.telemetry.home())
        assert home.latitude_deg == pytest.approx(-35.363261) and home.absolute_altitude_m == pytest.approx(584.0)

        assert await drone.param.get_param_float("ATC_RAT_RLL_P") == pytest.approx(DEFAULT_RATE_P)
        await drone.param.set_param_float("ATC_RAT_RLL_P", 0.25)
        assert await drone.param.get_param_float("ATC_RAT_RLL_P") == 0.25
        assert await drone.param.get_param_int("DISARM_DELAY") == 10
        everything = await drone.param.get_all_params()
        assert len(everything.float_params) + len(everything.int_params) > 150

        await drone.action.set_takeoff_altitude(8.0)
        await drone.action.arm()
        assert await first(drone.telemetry.armed(), lambda a: a)
        await drone.action.takeoff()
        await first(drone.telemetry.position(), lambda p: p.relative_altitude_m > 7.8)
        assert await first(drone.telemetry.in_air(), lambda v: v)
        assert str(await first(drone.telemetry.flight_mode())) == "OFFBOARD"     # GUIDED, as MAVSDK names it

        pos = await first(drone.telemetry.position())
        await drone.action.goto_location(pos.latitude_deg + 1e-4, pos.longitude_deg, pos.absolute_altitude_m + 2, 90)
        pv = await first(drone.telemetry.position_velocity_ned(),
                         lambda pv: abs(pv.position.north_m - 11.13) < 0.3 and abs(pv.velocity.north_m_s) < 0.1)
        assert pv.position.down_m == pytest.approx(-10.0, abs=0.3)
        # ArduCopter ignores DO_REPOSITION's yaw: the vehicle faces the target it flew to (north)
        att = await first(drone.telemetry.attitude_euler(), lambda a: abs(a.yaw_deg) < 2)
        assert abs(att.roll_deg) < 2

        await drone.action.hold()
        assert str(await first(drone.telemetry.flight_mode(), lambda m: str(m) == "HOLD")) == "HOLD"

        await drone.offboard.set_position_ned(PositionNedYaw(0.0, 0.0, -8.0, 0.0))
        await drone.offboard.start()
        await first(drone.telemetry.position_velocity_ned(),
                    lambda pv: math.hypot(pv.position.north_m, pv.position.east_m) < 0.3)
        await drone.offboard.set_velocity_ned(VelocityNedYaw(0.0, 2.0, 0.0, 0.0))
        await first(drone.telemetry.position_velocity_ned(), lambda pv: pv.velocity.east_m_s > 1.8)
        await drone.offboard.stop()

        await drone.action.land()
        assert str(await first(drone.telemetry.landed_state(), lambda s: str(s) == "LANDING")) == "LANDING"
        await first(drone.telemetry.armed(), lambda a: not a, timeout=120)
        assert str(await first(drone.telemetry.landed_state())) == "ON_GROUND"
        battery = await first(drone.telemetry.battery())
        assert 10.0 < battery.voltage_v < 12.7 and 0 < battery.remaining_percent <= 100

        await drone.action.arm()
        await drone.action.takeoff()
        await first(drone.telemetry.position(), lambda p: p.relative_altitude_m > 7.8)
        await drone.action.return_to_launch()
        assert str(await first(drone.telemetry.flight_mode(), lambda m: str(m) == "RETURN_TO_LAUNCH"))
        await first(drone.telemetry.armed(), lambda a: not a, timeout=120)

    asyncio.run(fly())


def test_mavsdk_grpc_mission_mission_raw_and_log_files(emulator):
    from mavsdk_grpc import System
    from mavsdk_grpc.mission import MissionItem, MissionPlan
    from mavsdk_grpc.mission_raw import MissionItem as RawItem

    def waypoint(lat, lon, alt):
        nan = float("nan")
        return MissionItem(lat, lon, alt, 5.0, True, nan, nan, MissionItem.CameraAction.NONE, nan, nan, nan, nan,
                           nan, MissionItem.VehicleAction.NONE)

    async def fly():
        drone = System(port=free_tcp_port())
        await drone.connect(system_address=f"udpin://0.0.0.0:{emulator.port}")
        await first(drone.telemetry.health(), lambda h: h.is_armable and h.is_home_position_ok)
        home = await first(drone.telemetry.home())
        lat, lon = home.latitude_deg, home.longitude_deg
        plan = MissionPlan([waypoint(lat + 1e-4, lon, 10), waypoint(lat + 1e-4, lon + 1e-4, 10),
                            waypoint(lat, lon + 1e-4, 10)])
        await drone.mission.upload_mission(plan)
        await drone.action.arm()
        await drone.action.takeoff()                         # ArduCopter: AUTO starts in the air
        await first(drone.telemetry.position(), lambda p: p.relative_altitude_m > 1.8)
        await drone.mission.start_mission()
        seen = []
        async for progress in drone.mission.mission_progress():
            seen.append(progress.current)
            if progress.total and progress.current == progress.total:
                break
        assert seen[-1] == 3 and seen == sorted(seen) and 1 in seen and 2 in seen
        assert await drone.mission.is_mission_finished()
        # reached within the acceptance radius (WPNAV_RADIUS, 2 m); then it settles on the last waypoint
        await first(drone.telemetry.position_velocity_ned(),
                    lambda pv: math.hypot(pv.position.north_m, pv.position.east_m - 9.08) < 0.3, timeout=20)

        # mission_raw with a home item at seq 0, as ArduPilot expects
        def raw(seq, command, x, y, z, frame=6):             # NaN yaw: only waypoints may (sanity_check_params)
            yaw = float("nan") if command == 16 else 0.0
            return RawItem(seq, frame, command, int(seq == 0), 1, 0.0, 0.0, 0.0, yaw, x, y, z, 0)
        items = [raw(0, 16, int(lat * 1e7), int(lon * 1e7), 584.0, frame=0),
                 raw(1, 16, int((lat + 2e-4) * 1e7), int(lon * 1e7), 15.0),
                 raw(2, 20, 0, 0, 0.0, frame=2)]
        await drone.mission_raw.upload_mission(items)
        back = await drone.mission_raw.download_mission()
        assert len(back) == 3 and back[1].x == items[1].x
        await drone.action.hold()                            # leave the finished AUTO, as ArduCopter needs
        await drone.mission_raw.start_mission()
        await first(drone.telemetry.armed(), lambda a: not a, timeout=120)   # ends with RTL and landing
        pv = await first(drone.telemetry.position_velocity_ned())
        assert math.hypot(pv.position.north_m, pv.position.east_m) < 1.0

        # the flight's onboard log through MAVSDK's log_files plugin (LOG_REQUEST_LIST / LOG_REQUEST_DATA)
        (entry,) = await drone.log_files.get_entries()
        assert entry.id == 1 and entry.size_bytes > 10_000
        path = emulator.workdir / "mavsdk.bin"
        async for progress in drone.log_files.download_log_file(entry, str(path)):
            if progress.progress >= 1.0:
                break
        on_disk = (emulator.workdir / "logs" / "00000001.BIN").read_bytes()
        assert path.read_bytes() == on_disk[:entry.size_bytes]

    asyncio.run(fly())


# --- the native mavsdk 4.x API --------------------------------------------------------------

def test_mavsdk_native_actions_params_and_telemetry(emulator):
    from mavsdk.asyncio import ComponentType, Configuration, Mavsdk
    from mavsdk.asyncio.plugins.action import ActionAsync
    from mavsdk.asyncio.plugins.offboard import OffboardAsync
    from mavsdk.asyncio.plugins.param import ParamAsync
    from mavsdk.asyncio.plugins.telemetry import TelemetryAsync
    from mavsdk.plugins.offboard import PositionNedYaw

    async def fly():
        sdk = Mavsdk(Configuration.create_with_component_type(ComponentType.GROUND_STATION))
        await sdk.add_any_connection(f"udpin://0.0.0.0:{emulator.port}")
        system = await sdk.first_autopilot(30.0)
        assert system is not None
        tel, act, par, off = TelemetryAsync(system), ActionAsync(system), ParamAsync(system), OffboardAsync(system)
        # HOME_POSITION (1 Hz, and on MAVSDK's request) may come after the first armable SYS_STATUS
        health = await first(tel.subscribe_health(), lambda h: h.is_armable and h.is_home_position_ok)
        assert health.is_global_position_ok and health.is_local_position_ok
        await par.set_param_float("PSC_POSXY_P", 1.25)
        assert await par.get_param_float("PSC_POSXY_P") == 1.25
        await act.set_takeoff_altitude(6.0)
        await act.arm()
        await act.takeoff()
        await first(tel.subscribe_position(), lambda p: p.relative_altitude_m > 5.8)
        pos = await tel.position()
        await act.goto_location(pos.latitude_deg, pos.longitude_deg + 1e-4, pos.absolute_altitude_m, 0.0)
        await first(tel.subscribe_position_velocity_ned(),
                    lambda pv: abs(pv.position.east_m - 9.08) < 0.3 and abs(pv.velocity.east_m_s) < 0.1)
        await act.hold()                                  # 4.1 sends BRAKE
        await first(tel.subscribe_flight_mode(), lambda m: m.name == "HOLD")
        await off.set_position_ned(PositionNedYaw(0.0, 0.0, -6.0, 0.0))
        await off.start()
        await first(tel.subscribe_position_velocity_ned(),
                    lambda pv: math.hypot(pv.position.north_m, pv.position.east_m) < 0.3)
        await off.stop()
        await act.land()
        await first(tel.subscribe_armed(), lambda a: not a, timeout=120)
        sdk.destroy()

    asyncio.run(fly())


def test_mavsdk_grpc_geofence_upload_is_enforced(emulator):
    from mavsdk_grpc import System
    from mavsdk_grpc.action import ActionError
    from mavsdk_grpc.geofence import FenceType, GeofenceData, Point, Polygon

    async def fly():
        drone = System(port=free_tcp_port())
        await drone.connect(system_address=f"udpin://0.0.0.0:{emulator.port}")
        await first(drone.telemetry.health(), lambda h: h.is_armable and h.is_home_position_ok)
        home = await first(drone.telemetry.home())
        lat, lon, d = home.latitude_deg, home.longitude_deg, 0.0003          # a square of about 67 m
        square = Polygon([Point(lat + d, lon + d), Point(lat + d, lon - d), Point(lat - d, lon - d),
                          Point(lat - d, lon + d)], FenceType.INCLUSION)
        await drone.geofence.upload_geofence(GeofenceData([square], []))
        await drone.param.set_param_int("FENCE_TYPE", 4)
        await drone.param.set_param_int("FENCE_ENABLE", 1)
        await drone.action.arm()
        await drone.action.takeoff()
        pos = await first(drone.telemetry.position(), lambda p: p.relative_altitude_m > 1.9)
        with pytest.raises(ActionError, match="FAILED"):                  # outside the fence: refused
            await drone.action.goto_location(lat + 0.001, lon, pos.absolute_altitude_m, 0)
        await drone.action.goto_location(lat + 0.0002, lon, pos.absolute_altitude_m, 0)   # inside: flown
        await first(drone.telemetry.position_velocity_ned(), lambda pv: abs(pv.position.north_m - 22.26) < 0.5)
        await drone.action.land()
        await first(drone.telemetry.armed(), lambda a: not a, timeout=120)

    asyncio.run(fly())
