#!/usr/bin/python3
"""Drive a Mirage planning server from Python: the whole API in one script.

Against a running ``mirage-server`` this:

1. lists the server's policies (``mirage.v1.Planner/ListPolicies``);
2. checks health (``grpc.health.v1.Health/Check``) of the server, of the
   ``mirage.v1.Planner`` service and of the chosen policy;
3. plans one cycle (``Plan``) for a synthetic 720-beam UST-10LX scan of a
   corridor with a box ahead, the goal beyond it, and prints the command,
   mode, diagnostics and model version;
4. runs a short ``PlanStream`` session: each cycle the robot is moved by the
   last command, the scan is re-cast from its new pose, the goal is sent in
   the odometry frame, and the previous response's ``planner_state`` goes back;
5. sends a scan with a NaN range and shows the INVALID_ARGUMENT it gets.

Every call carries a deadline (``--timeout``). Any failed call prints
``error: CODE: details`` and exits 1.

Usage::

    mirage-server --models models --address 127.0.0.1:0   # prints the port
    /usr/bin/python3 examples/python/plan_example.py --server 127.0.0.1:PORT

Helper flags: ``--generated-dir`` (or ``$MIRAGE_PY_GEN_DIR``) keeps the
generated ``*_pb2.py`` modules between runs; see ``mirage_client.py``.
"""

from __future__ import annotations

import argparse
import math
import queue
import sys
from dataclasses import dataclass
from typing import Any, Iterator, Sequence

import grpc

from mirage_client import (HealthStub, PlannerStub, ProtoError, Protos,
                           describe_error, load_protos)

# The Jackal's Hokuyo UST-10LX: 720 beams over 270 degrees, 30 m.
BEAMS = 720
ANGLE_MIN = -2.35619449
ANGLE_INCREMENT = 2.0 * 2.35619449 / (BEAMS - 1)
RANGE_MAX = 30.0

Segment = tuple[float, float, float, float]  # x0, y0, x1, y1 (odometry frame)


def box(cx: float, cy: float, sx: float, sy: float) -> list[Segment]:
    """The four sides of an axis-aligned box centred on (cx, cy)."""
    x0, x1, y0, y1 = cx - sx / 2, cx + sx / 2, cy - sy / 2, cy + sy / 2
    return [(x0, y0, x1, y0), (x1, y0, x1, y1),
            (x1, y1, x0, y1), (x0, y1, x0, y0)]


# The world: a 2.4 m wide corridor along +x with a 0.4 x 0.6 m box 1.5 m
# ahead of the robot's start (the origin, facing +x); the goal lies past it.
WORLD: list[Segment] = [(-1.0, -1.2, 8.0, -1.2), (-1.0, 1.2, 8.0, 1.2),
                        *box(1.5, 0.0, 0.4, 0.6)]
GOAL = (4.0, 0.0)


@dataclass
class Pose:
    """A planar pose in the odometry frame (m, m, rad)."""

    x: float = 0.0
    y: float = 0.0
    yaw: float = 0.0

    def advance(self, v: float, w: float, dt: float) -> None:
        """Integrates the unicycle model over ``dt`` seconds."""
        self.x += v * math.cos(self.yaw) * dt
        self.y += v * math.sin(self.yaw) * dt
        self.yaw = math.remainder(self.yaw + w * dt, math.tau)


def ray_distance(px: float, py: float, dx: float, dy: float,
                 segment: Segment) -> float:
    """Distance along the unit ray (p, d) to ``segment``; inf if it misses."""
    x0, y0, x1, y1 = segment
    ex, ey = x1 - x0, y1 - y0
    denom = dx * ey - dy * ex
    if abs(denom) < 1e-12:
        return math.inf
    qx, qy = x0 - px, y0 - py
    t = (qx * ey - qy * ex) / denom  # along the ray
    s = (qx * dy - qy * dx) / denom  # along the segment, 0..1
    return t if t >= 0.0 and 0.0 <= s <= 1.0 else math.inf


def cast_scan(pose: Pose) -> list[float]:
    """The UST-10LX ranges seen from ``pose``: +inf where nothing returns."""
    ranges = []
    for i in range(BEAMS):
        a = pose.yaw + ANGLE_MIN + i * ANGLE_INCREMENT
        dx, dy = math.cos(a), math.sin(a)
        r = min(ray_distance(pose.x, pose.y, dx, dy, s) for s in WORLD)
        ranges.append(r if r <= RANGE_MAX else math.inf)
    return ranges


def laser_scan(pb: Any, ranges: Sequence[float]) -> Any:
    """A mirage.v1.LaserScan of the UST-10LX layout with ``ranges``."""
    return pb.LaserScan(
        angle_min=ANGLE_MIN,
        angle_max=ANGLE_MIN + (len(ranges) - 1) * ANGLE_INCREMENT,
        angle_increment=ANGLE_INCREMENT,
        range_min=0.0,
        range_max=RANGE_MAX,
        ranges=ranges)


def robot_frame_goal(pb: Any, pose: Pose) -> Any:
    """GOAL as a mirage.v1.Goal in the robot frame of ``pose``."""
    dx, dy = GOAL[0] - pose.x, GOAL[1] - pose.y
    c, s = math.cos(pose.yaw), math.sin(pose.yaw)
    return pb.Goal(robot_frame=pb.Point2D(x=c * dx + s * dy,
                                          y=-s * dx + c * dy))


def odom_frame_goal(pb: Any, pose: Pose) -> Any:
    """GOAL as a mirage.v1.Goal in the odometry frame, with the robot pose."""
    return pb.Goal(odom_frame=pb.OdomGoal(
        goal=pb.Point2D(x=GOAL[0], y=GOAL[1]),
        robot_pose=pb.Pose2D(x=pose.x, y=pose.y, yaw=pose.yaw)))


def describe_response(pb: Any, response: Any) -> str:
    """One line: the command and the mode."""
    return (f"cmd v={response.cmd.v:.4f} m/s w={response.cmd.w:.4f} rad/s "
            f"mode={pb.Mode.Name(response.mode)}")


def list_policies(pb: Any, planner: PlannerStub, timeout: float) -> list[str]:
    """Prints every policy of the server and returns their names."""
    reply = planner.ListPolicies(pb.ListPoliciesRequest(), timeout=timeout)
    print(f"policies: {len(reply.policies)}")
    for p in reply.policies:
        print(f"  policy {p.name} kind={p.kind} "
              f"technique={pb.Technique.Name(p.technique)} "
              f"safety={str(p.safety).lower()} beams={p.lidar.beams} "
              f"model_version={p.model_version or '-'}")
    return [p.name for p in reply.policies]


def check_health(protos: Protos, health: HealthStub, policy: str,
                 timeout: float) -> bool:
    """Prints the serving status of the server, the service and ``policy``."""
    hpb = protos.health
    serving = True
    for service in ("", "mirage.v1.Planner", policy):
        reply = health.Check(hpb.HealthCheckRequest(service=service),
                             timeout=timeout)
        status = hpb.HealthCheckResponse.ServingStatus.Name(reply.status)
        print(f"health {service or '(server)'}: {status}")
        serving = serving and reply.status == hpb.HealthCheckResponse.SERVING
    return serving


def plan_once(pb: Any, planner: PlannerStub, policy: str,
              timeout: float) -> None:
    """One Plan call from the start pose; prints everything it returns."""
    start = Pose()
    request = pb.PlanRequest(
        policy=policy,
        scan=laser_scan(pb, cast_scan(start)),
        goal=robot_frame_goal(pb, start),
        velocity=pb.Twist2D(v=0.5, w=0.0))
    response = planner.Plan(request, timeout=timeout)
    d = response.diagnostics
    print(f"plan: {describe_response(pb, response)}")
    print(f"plan diagnostics: local_goal=({d.local_goal.x:.3f}, "
          f"{d.local_goal.y:.3f}) "
          f"collision_probability={d.collision_probability:.3f} "
          f"planned_path={str(d.planned_path).lower()} "
          f"reason={d.reason or '-'}")
    print(f"plan model_version: {response.model_version or '-'}")
    print(f"plan compute_us: {response.compute_us:.1f} "
          f"planner_state: {len(response.planner_state)} bytes")


def plan_stream(pb: Any, planner: PlannerStub, policy: str, cycles: int,
                dt: float, timeout: float) -> int:
    """A PlanStream session of ``cycles`` control cycles; returns the count.

    Each request depends on the previous response (the robot moves by its
    command, and its planner_state goes back), so requests are fed to the
    stream from a queue as the responses arrive. ``timeout`` is the deadline
    of the whole session.
    """
    pending: queue.Queue[Any] = queue.Queue()
    done = object()
    requests: Iterator[Any] = iter(pending.get, done)
    pose = Pose()
    velocity = pb.Twist2D()

    def request(state: bytes) -> Any:
        return pb.PlanRequest(policy=policy,
                              scan=laser_scan(pb, cast_scan(pose)),
                              goal=odom_frame_goal(pb, pose),
                              velocity=velocity, planner_state=state)

    pending.put(request(b""))  # empty state: a new session
    responses = planner.PlanStream(requests, timeout=timeout)
    count = 0
    try:
        for response in responses:
            count += 1
            print(f"stream {count}: pose=({pose.x:.3f}, {pose.y:.3f}, "
                  f"{pose.yaw:.3f}) {describe_response(pb, response)} "
                  f"state={len(response.planner_state)} bytes")
            if count == cycles:
                pending.put(done)  # half-close; the server then ends the call
                continue
            pose.advance(response.cmd.v, response.cmd.w, dt)
            velocity = pb.Twist2D(v=response.cmd.v, w=response.cmd.w)
            pending.put(request(response.planner_state))
    except BaseException:
        responses.cancel()
        pending.put(done)
        raise
    print(f"stream: {count} responses; robot at ({pose.x:.3f}, "
          f"{pose.y:.3f}, {pose.yaw:.3f})")
    return count


def show_invalid_request(pb: Any, planner: PlannerStub, policy: str,
                         timeout: float) -> bool:
    """Sends a scan with a NaN range; True if the server refused it.

    Validation errors come back as INVALID_ARGUMENT with a message naming
    the offending field; no command is computed from invalid input.
    """
    ranges = cast_scan(Pose())
    ranges[BEAMS // 2] = math.nan
    request = pb.PlanRequest(policy=policy, scan=laser_scan(pb, ranges),
                             goal=robot_frame_goal(pb, Pose()))
    try:
        planner.Plan(request, timeout=timeout)
    except grpc.RpcError as error:
        print(f"invalid request: {describe_error(error)}")
        return isinstance(error, grpc.Call) and (
            error.code() == grpc.StatusCode.INVALID_ARGUMENT)
    print("invalid request: unexpectedly accepted")
    return False


def parse_args(argv: Sequence[str] | None) -> argparse.Namespace:
    """The command line."""
    parser = argparse.ArgumentParser(
        description="Plan with a Mirage server: policies, health, Plan, "
                    "PlanStream and an invalid request.")
    parser.add_argument("--server", default="127.0.0.1:50051",
                        help="host:port of mirage-server "
                             "(default: %(default)s)")
    parser.add_argument("--policy", default="hlsd-1.0-safety",
                        help="policy to plan with (default: %(default)s)")
    parser.add_argument("--cycles", type=int, default=10,
                        help="PlanStream cycles (default: %(default)s)")
    parser.add_argument("--dt", type=float, default=0.1,
                        help="seconds the robot moves between stream cycles "
                             "(default: %(default)s)")
    parser.add_argument("--timeout", type=float, default=5.0,
                        help="deadline of each call, seconds "
                             "(default: %(default)s)")
    parser.add_argument("--generated-dir",
                        help="where the *_pb2.py modules are kept "
                             "(default: $MIRAGE_PY_GEN_DIR, else a temp dir)")
    parser.add_argument("--proto-dir",
                        help="root of the .proto files "
                             "(default: $MIRAGE_PROTO_DIR, else ../../proto)")
    args = parser.parse_args(argv)
    if args.cycles < 1:
        parser.error("--cycles must be at least 1")
    if args.timeout <= 0:
        parser.error("--timeout must be positive")
    return args


def main(argv: Sequence[str] | None = None) -> int:
    """Runs the five steps; 0 if all went as expected, 1 otherwise."""
    args = parse_args(argv)
    try:
        protos = load_protos(args.generated_dir, args.proto_dir)
    except ProtoError as error:
        print(f"error: {error}", file=sys.stderr)
        return 1
    pb = protos.planner
    print(f"server: {args.server}")
    with grpc.insecure_channel(args.server) as channel:
        planner = PlannerStub(channel, protos)
        health = HealthStub(channel, protos)
        try:
            names = list_policies(pb, planner, args.timeout)
            if args.policy not in names:
                print(f"error: the server has no policy {args.policy!r}",
                      file=sys.stderr)
                return 1
            ok = check_health(protos, health, args.policy, args.timeout)
            plan_once(pb, planner, args.policy, args.timeout)
            count = plan_stream(pb, planner, args.policy, args.cycles,
                                args.dt, args.timeout)
            ok = ok and count == args.cycles
            ok = show_invalid_request(pb, planner, args.policy,
                                      args.timeout) and ok
        except grpc.RpcError as error:
            print(f"error: {describe_error(error)}", file=sys.stderr)
            return 1
    print("done" if ok else "done, with unexpected results")
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
