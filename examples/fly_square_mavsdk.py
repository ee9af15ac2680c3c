"""The same square as fly_square.py, with MAVSDK-Python: take off, offboard position targets, land.

    xquad-sitl                                         # terminal 1 (also sends to udp:127.0.0.1:14540)
    python examples/fly_square_mavsdk.py               # terminal 2
    python examples/fly_square_mavsdk.py udpin://0.0.0.0:14550

Written for MAVSDK's classic asyncio API with its mavsdk_server: the `mavsdk-grpc` package
(`pip install mavsdk-grpc`), which `mavsdk` <= 3 also provided under the name `mavsdk`.
MAVSDK names ArduCopter's GUIDED "OFFBOARD" while taking off and flying offboard, and BRAKE "HOLD".
Its mavsdk_server listens on a free gRPC port the OS gives (its default, 50051, may be taken by another
mavsdk_server: the script would then wait for it forever).
"""
import asyncio
import socket
import sys

try:
    from mavsdk_grpc import System
    from mavsdk_grpc.offboard import PositionNedYaw
except ImportError:                                   # mavsdk <= 3
    from mavsdk import System
    from mavsdk.offboard import PositionNedYaw

SIDE_M, ALT_M = 20.0, 10.0
CORNERS = [(SIDE_M, 0.0), (SIDE_M, SIDE_M), (0.0, SIDE_M), (0.0, 0.0)]     # north, east [m] from home


def free_port() -> int:
    with socket.socket(socket.AF_INET, socket.SOCK_STREAM) as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


async def main(url: str) -> None:
    drone = System(port=free_port())
    await drone.connect(system_address=url)
    async for state in drone.core.connection_state():
        if state.is_connected:
            print("connected")
            break
    async for health in drone.telemetry.health():            # EKF ready, home set: armable
        if health.is_armable and health.is_home_position_ok:
            break

    await drone.action.set_takeoff_altitude(ALT_M)
    await drone.action.arm()
    await drone.action.takeoff()
    async for position in drone.telemetry.position():
        if position.relative_altitude_m > ALT_M - 0.3:
            print(f"took off to {ALT_M:g} m")
            break

    # Offboard: MAVSDK streams the latest setpoint (SET_POSITION_TARGET_LOCAL_NED) for us.
    await drone.offboard.set_position_ned(PositionNedYaw(0.0, 0.0, -ALT_M, 0.0))
    await drone.offboard.start()
    for north, east in CORNERS:
        await drone.offboard.set_position_ned(PositionNedYaw(north, east, -ALT_M, 0.0))
        async for pv in drone.telemetry.position_velocity_ned():
            p, v = pv.position, pv.velocity
            if abs(p.north_m - north) < 0.2 and abs(p.east_m - east) < 0.2 and abs(v.north_m_s) + abs(v.east_m_s) < 0.2:
                print(f"  at north {p.north_m:6.2f} m, east {p.east_m:6.2f} m, altitude {-p.down_m:5.2f} m")
                break
    await drone.offboard.stop()

    await drone.action.land()
    async for armed in drone.telemetry.armed():            # ArduCopter disarms by itself once landed
        if not armed:
            print("landed and disarmed")
            break


if __name__ == "__main__":
    asyncio.run(main(sys.argv[1] if len(sys.argv) > 1 else "udpin://0.0.0.0:14540"))
