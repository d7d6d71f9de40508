"""Sends Plan and PlanStream calls over raw HTTP/2 with a grpc-timeout the gRPC libraries
never send.

gRPC's C++ client rounds a deadline up to whole milliseconds on the wire, so it cannot send
the "grpc-timeout: 1u" (one microsecond) with which an independent client found an expired
Plan answered OK (issue 14). This probe frames HTTP/2 itself (Debian's python3-hyperframe and
python3-hpack; the PlanRequest from python3-protobuf through the example's loader). On one
connection it opens --count streams with that header and a gRPC-framed PlanRequest for each
of three cases - a SLOW Plan (about 10 ms to plan), a FAST Plan (well under a millisecond: the
server once planned it and answered OK within the 1 ms it keeps for "1u", 18 times in 20) and
the FAST request as a PlanStream's one message - then each case once with a 5 s timeout, and
reads every header block and data frame the server sends for each stream.

A server may answer one stream twice: gRPC core's own deadline timer sends trailers
("Deadline Exceeded") and the handler's status follows on the closed stream. The handler's
is what a client that keeps the last trailers sees (the independent client saw OK), so every
block counts: an expired call passes only if no block says grpc-status 0.

Exit status 0 when every expired call was answered with a status, none of them OK and none
with a response message, and every timed call was answered OK with one.
"""
import argparse
import socket
import struct
import sys
import time
from pathlib import Path

import hpack
from hyperframe.frame import (ContinuationFrame, DataFrame, Frame, GoAwayFrame, HeadersFrame,
                              PingFrame, SettingsFrame, WindowUpdateFrame)

sys.path.insert(0, str(Path(__file__).resolve().parents[2] / "examples" / "python"))
import mirage_client  # noqa: E402  (the example's protoc-at-run-time loader)

PREFACE = b"PRI * HTTP/2.0\r\n\r\nSM\r\n\r\n"


def grpc_frame(req) -> bytes:
    payload = req.SerializeToString()
    return b"\x00" + struct.pack(">I", len(payload)) + payload


def slow_request_bytes(pb) -> bytes:
    """A dwa request that takes about 10 ms to plan: 100000 beams (the most a scan may have)
    with returns 3 m away and a global path of 10000 points (the most a path may have), so its
    server-side deadline (gRPC rounds 1 us up to 1 ms) has passed before the command is ready
    even if the server began planning it."""
    beams = 100000
    inc = 2.0 * 2.35619449 / (beams - 1)
    req = pb.PlanRequest(policy="dwa")
    req.scan.angle_min = -2.35619449
    req.scan.angle_increment = inc
    req.scan.angle_max = -2.35619449 + (beams - 1) * inc
    req.scan.range_max = 30.0
    req.scan.ranges.extend([3.0] * beams)
    req.goal.robot_frame.x = 4.0
    for i in range(10000):
        req.global_path.points.add(x=4.0 * i / 10000.0)
    return grpc_frame(req)


def fast_request_bytes(pb, policy: str) -> bytes:
    """The independent client's request: 720 +inf ranges (a UST-10LX seeing nothing), velocity
    (0.3, 0), no global path; planned in well under a millisecond, so only the check before
    planning (a deadline under 1 ms away counts as passed) keeps it from an OK answer."""
    req = pb.PlanRequest(policy=policy)
    req.scan.angle_min = -2.35619449
    req.scan.angle_increment = 2.0 * 2.35619449 / 719
    req.scan.angle_max = 2.35619449
    req.scan.range_max = 30.0
    req.scan.ranges.extend([float("inf")] * 720)
    req.velocity.v = 0.3
    req.goal.robot_frame.x = 10.0
    return grpc_frame(req)


class RawConnection:
    def __init__(self, host: str, port: int) -> None:
        self.sock = socket.create_connection((host, port), timeout=10)
        self.authority = f"{host}:{port}"
        self.encoder, self.decoder = hpack.Encoder(), hpack.Decoder()
        self.buffer = b""
        self.next_stream = 1
        self.blocks: dict[int, list[dict[str, str]]] = {}  # stream -> decoded header blocks
        self.data: dict[int, int] = {}  # stream -> bytes of response messages received
        self.ended: set[int] = set()
        self.pending: tuple[int, bytes] | None = None  # a header block awaiting CONTINUATION
        self.sock.sendall(PREFACE + SettingsFrame(0).serialize())

    def start_call(self, path: str, body: bytes, timeout: str) -> int:
        stream = self.next_stream
        self.next_stream += 2
        headers = HeadersFrame(stream, self.encoder.encode([
            (":method", "POST"), (":scheme", "http"), (":path", path),
            (":authority", self.authority), ("content-type", "application/grpc"),
            ("te", "trailers"), ("grpc-timeout", timeout)]))
        headers.flags.add("END_HEADERS")
        out = headers.serialize()
        for at in range(0, len(body), 16384):  # the default SETTINGS_MAX_FRAME_SIZE
            data = DataFrame(stream, body[at:at + 16384])
            if at + 16384 >= len(body):
                data.flags.add("END_STREAM")
            out += data.serialize()
        self.sock.sendall(out)
        return stream

    def _frame(self, frame: Frame) -> None:
        if isinstance(frame, SettingsFrame) and "ACK" not in frame.flags:
            self.sock.sendall(SettingsFrame(0, flags=["ACK"]).serialize())
        elif isinstance(frame, PingFrame) and "ACK" not in frame.flags:
            self.sock.sendall(PingFrame(0, frame.opaque_data, flags=["ACK"]).serialize())
        elif isinstance(frame, DataFrame) and frame.flow_controlled_length:
            self.data[frame.stream_id] = self.data.get(frame.stream_id, 0) + len(frame.data)
            for sid in (0, frame.stream_id):
                self.sock.sendall(WindowUpdateFrame(sid, frame.flow_controlled_length).serialize())
        elif isinstance(frame, GoAwayFrame):
            raise RuntimeError(f"GOAWAY (error {frame.error_code})")
        if isinstance(frame, (HeadersFrame, ContinuationFrame)):
            sid, block = self.pending if self.pending else (frame.stream_id, b"")
            block += frame.data
            if "END_HEADERS" in frame.flags:
                self.blocks.setdefault(sid, []).append(dict(self.decoder.decode(block)))
                self.pending = None
            else:
                self.pending = (sid, block)
        if "END_STREAM" in getattr(frame, "flags", ()):
            self.ended.add(frame.stream_id)

    def read(self, until: float) -> bool:
        """Reads frames until 'until' (time.monotonic()); False when the server closed."""
        while time.monotonic() < until:
            self.sock.settimeout(max(until - time.monotonic(), 0.001))
            try:
                data = self.sock.recv(65536)
            except socket.timeout:
                return True
            if not data:
                return False
            self.buffer += data
            while len(self.buffer) >= 9:
                frame, length = Frame.parse_frame_header(memoryview(self.buffer[:9]))
                if len(self.buffer) < 9 + length:
                    break
                frame.parse_body(memoryview(self.buffer[9:9 + length]))
                self.buffer = self.buffer[9 + length:]
                self._frame(frame)
        return True

    def statuses(self, stream: int) -> list[str]:
        return [b["grpc-status"] for b in self.blocks.get(stream, []) if "grpc-status" in b]


def run_case(conn: RawConnection, name: str, path: str, bodies: list[bytes], count: int) -> bool:
    """'count' calls of 'path' with "grpc-timeout: 1u" (cycling through 'bodies'), then one per
    body with 5 s; True when each expired call got a status, none OK and no response message,
    and each timed one OK with a response."""
    expired = []
    for k in range(count):
        expired.append(conn.start_call(path, bodies[k % len(bodies)], "1u"))
        conn.read(time.monotonic() + 0.05)  # answers, and any second answer, arrive meanwhile
    timed = [conn.start_call(path, body, "5S") for body in bodies]
    deadline = time.monotonic() + 10
    while not all(s in conn.ended for s in timed) and time.monotonic() < deadline:
        if not conn.read(time.monotonic() + 0.1):
            break
    conn.read(time.monotonic() + 0.2)  # stragglers
    answered_ok = [s for s in expired if "0" in conn.statuses(s)]
    with_message = [s for s in expired if conn.data.get(s, 0) > 0]
    unanswered = [s for s in expired if not conn.statuses(s)]
    seen = sorted({st for s in expired for st in conn.statuses(s)})
    timed_ok = all(conn.statuses(s) == ["0"] and conn.data.get(s, 0) > 0 for s in timed)
    print(f"{name}: grpc-timeout 1u: {len(expired)} calls, {len(answered_ok)} answered OK, "
          f"{len(with_message)} with a response, {len(unanswered)} unanswered, statuses seen "
          f"{seen}; 5S: statuses {[conn.statuses(s) for s in timed]}")
    return not answered_ok and not with_message and not unanswered and timed_ok


def main() -> int:
    parser = argparse.ArgumentParser()
    parser.add_argument("--server", required=True, help="host:port")
    parser.add_argument("--count", type=int, default=20, help="expired calls per case")
    parser.add_argument("--generated-dir")
    args = parser.parse_args()
    host, port = args.server.rsplit(":", 1)
    pb = mirage_client.load_protos(args.generated_dir).planner
    slow = [slow_request_bytes(pb)]
    fast = [fast_request_bytes(pb, policy) for policy in ("hlsd-1.0", "lfh-1.0")]
    conn = RawConnection(host, int(port))
    # The server's SETTINGS and window updates (gRPC opens its windows to 4 MiB) before the
    # 500 kB requests: the HTTP/2 default window is 64 KiB, and this probe sends no more.
    conn.read(time.monotonic() + 0.2)
    results = [run_case(conn, "SLOW Plan", "/mirage.v1.Planner/Plan", slow, args.count),
               run_case(conn, "FAST Plan", "/mirage.v1.Planner/Plan", fast, args.count),
               run_case(conn, "FAST PlanStream", "/mirage.v1.Planner/PlanStream", fast,
                        args.count)]
    return 0 if all(results) else 1


if __name__ == "__main__":
    sys.exit(main())
