"""A small, explicit Python client for the Mirage planning service.

Two parts:

* :func:`load_protos` finds or generates the protobuf message classes for
  ``mirage.v1`` (proto/mirage/v1/planner_service.proto) and ``grpc.health.v1``
  (proto/grpc/health/v1/health.proto) with ``protoc --python_out``. No gRPC
  code generator is needed: the stubs below are built by hand.
* :class:`PlannerStub` and :class:`HealthStub` bind each RPC of those services
  to a channel with ``channel.unary_unary`` / ``channel.stream_stream``, the
  method path and the message classes' (de)serializers.

It needs only ``grpcio`` and ``protobuf`` (Debian 12: ``python3-grpcio`` 1.51,
``python3-protobuf`` 3.21) and a ``protoc`` no newer than that protobuf
runtime (Debian 12's ``protobuf-compiler`` 3.21).

Where the generated modules go: the ``generated_dir`` argument, else the
``MIRAGE_PY_GEN_DIR`` environment variable, else a temporary directory removed
when the process exits. A directory whose modules are newer than the .proto
files is used as it is; otherwise they are (re)generated. ``protoc`` is taken
from ``PROTOC`` or the ``PATH``; the .proto files from ``proto_dir``, else
``MIRAGE_PROTO_DIR``, else the repository's ``proto/`` next to this file.
"""

from __future__ import annotations

import atexit
import importlib.util
import os
import re
import shutil
import subprocess
import tempfile
from dataclasses import dataclass
from pathlib import Path
from types import ModuleType
from typing import Any

import google.protobuf
import grpc

PLANNER_PROTO = "mirage/v1/planner_service.proto"
HEALTH_PROTO = "grpc/health/v1/health.proto"
_PROTOS = (PLANNER_PROTO, HEALTH_PROTO)
_REPO_PROTO_DIR = Path(__file__).resolve().parent.parent.parent / "proto"


class ProtoError(RuntimeError):
    """The message classes could not be found or generated."""


@dataclass(frozen=True)
class Protos:
    """The generated message modules.

    Attributes:
        planner: ``mirage/v1/planner_service_pb2`` (PlanRequest, Mode, ...).
        health: ``grpc/health/v1/health_pb2`` (HealthCheckRequest, ...).
    """

    planner: Any
    health: Any


_loaded: dict[Path, Protos] = {}


def _pb2_path(out_dir: Path, proto: str) -> Path:
    """Where ``protoc --python_out=out_dir`` writes the module of ``proto``."""
    return out_dir / (proto[: -len(".proto")] + "_pb2.py")


def _series(version: str, compiler: bool) -> int:
    """The release series of a protoc or protobuf-python version string.

    protoc 3.21.12 and python protobuf 4.21.12 are both series 21; from
    series 22 on protoc drops the "3." (protoc 25.1, python 4.25.1).
    """
    numbers = [int(n) for n in re.findall(r"\d+", version)[:2]]
    if len(numbers) < 2:
        raise ProtoError(f"cannot parse the protobuf version {version!r}")
    major, minor = numbers
    if compiler and major != 3:
        return major
    return minor


def _protoc() -> str:
    """The protoc to run; checked against the protobuf runtime's version."""
    protoc = os.environ.get("PROTOC") or shutil.which("protoc")
    if not protoc:
        raise ProtoError(
            "protoc not found: install protobuf-compiler or set PROTOC")
    out = subprocess.run([protoc, "--version"], capture_output=True,
                         text=True, check=False)
    if out.returncode != 0:
        raise ProtoError(f"{protoc} --version failed: {out.stderr.strip()}")
    runtime = google.protobuf.__version__
    if _series(out.stdout, True) > _series(runtime, False):
        raise ProtoError(
            f"{protoc} is {out.stdout.strip()}, newer than the protobuf "
            f"runtime {runtime}: its code would not load; use a protoc of "
            f"the same release (Debian: protobuf-compiler)")
    return protoc


def _up_to_date(out_dir: Path, proto_dir: Path) -> bool:
    """Whether each module in ``out_dir`` is newer than its .proto file."""
    for proto in _PROTOS:
        module = _pb2_path(out_dir, proto)
        if not module.is_file():
            return False
        if module.stat().st_mtime < (proto_dir / proto).stat().st_mtime:
            return False
    return True


def _generate(out_dir: Path, proto_dir: Path) -> None:
    """Runs protoc into a scratch directory, then moves the modules into place.

    Moving each finished file with ``os.replace`` keeps a concurrent reader of
    the same ``out_dir`` from ever seeing a half-written module.
    """
    for proto in _PROTOS:
        if not (proto_dir / proto).is_file():
            raise ProtoError(f"{proto_dir / proto} not found: set "
                             f"MIRAGE_PROTO_DIR or pass --proto-dir")
    out_dir.mkdir(parents=True, exist_ok=True)
    scratch = Path(tempfile.mkdtemp(prefix=".protoc-", dir=out_dir))
    try:
        cmd = [_protoc(), f"-I{proto_dir}", f"--python_out={scratch}",
               *_PROTOS]
        out = subprocess.run(cmd, capture_output=True, text=True, check=False)
        if out.returncode != 0:
            raise ProtoError(f"{' '.join(cmd)} failed: {out.stderr.strip()}")
        for proto in _PROTOS:
            target = _pb2_path(out_dir, proto)
            target.parent.mkdir(parents=True, exist_ok=True)
            os.replace(_pb2_path(scratch, proto), target)
    finally:
        shutil.rmtree(scratch, ignore_errors=True)


def _import(path: Path, name: str) -> ModuleType:
    """Imports one generated module from its file.

    The modules are loaded by path, not through ``sys.path``: a generated
    ``grpc/`` directory on ``sys.path`` would collide with the grpc package.
    """
    spec = importlib.util.spec_from_file_location(name, path)
    if spec is None or spec.loader is None:
        raise ProtoError(f"cannot import {path}")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def load_protos(generated_dir: str | os.PathLike[str] | None = None,
                proto_dir: str | os.PathLike[str] | None = None) -> Protos:
    """Finds or generates the message modules and imports them.

    Args:
        generated_dir: where the ``*_pb2.py`` modules live or are written
            (default: ``$MIRAGE_PY_GEN_DIR``, else a temporary directory).
        proto_dir: the root the .proto files are found under (default:
            ``$MIRAGE_PROTO_DIR``, else the repository's ``proto/``).

    Returns:
        The imported modules; the same object for the same directory.

    Raises:
        ProtoError: protoc or a .proto file is missing, or protoc failed.
    """
    protos_root = Path(proto_dir or os.environ.get("MIRAGE_PROTO_DIR")
                       or _REPO_PROTO_DIR)
    gen = generated_dir or os.environ.get("MIRAGE_PY_GEN_DIR")
    if gen:
        out_dir = Path(gen).resolve()
        if out_dir in _loaded:
            return _loaded[out_dir]
        if not _up_to_date(out_dir, protos_root):
            _generate(out_dir, protos_root)
    else:
        out_dir = Path(tempfile.mkdtemp(prefix="mirage-pb2-"))
        atexit.register(shutil.rmtree, out_dir, ignore_errors=True)
        _generate(out_dir, protos_root)
    protos = Protos(
        planner=_import(_pb2_path(out_dir, PLANNER_PROTO),
                        "mirage_v1_planner_service_pb2"),
        health=_import(_pb2_path(out_dir, HEALTH_PROTO),
                       "grpc_health_v1_health_pb2"))
    _loaded[out_dir] = protos
    return protos


def _unary(channel: grpc.Channel, method: str, request: Any,
           response: Any) -> grpc.UnaryUnaryMultiCallable:
    """A unary-unary callable for ``method`` with the messages' codecs."""
    return channel.unary_unary(
        method,
        request_serializer=request.SerializeToString,
        response_deserializer=response.FromString)


class PlannerStub:
    """The ``mirage.v1.Planner`` service on a channel.

    Each attribute is a gRPC multi-callable: call it with the request (an
    iterator of requests for ``PlanStream``) and ``timeout=`` seconds.

    Attributes:
        Plan: PlanRequest -> PlanResponse.
        PlanStream: iterator of PlanRequest -> iterator of PlanResponse, one
            response per request, in order.
        Hallucinate: HallucinateRequest -> HallucinateResponse.
        ListPolicies: ListPoliciesRequest -> ListPoliciesResponse.
    """

    SERVICE = "/mirage.v1.Planner/"

    def __init__(self, channel: grpc.Channel, protos: Protos) -> None:
        pb = protos.planner
        self.Plan = _unary(channel, self.SERVICE + "Plan",
                           pb.PlanRequest, pb.PlanResponse)
        self.PlanStream = channel.stream_stream(
            self.SERVICE + "PlanStream",
            request_serializer=pb.PlanRequest.SerializeToString,
            response_deserializer=pb.PlanResponse.FromString)
        self.Hallucinate = _unary(channel, self.SERVICE + "Hallucinate",
                                  pb.HallucinateRequest,
                                  pb.HallucinateResponse)
        self.ListPolicies = _unary(channel, self.SERVICE + "ListPolicies",
                                   pb.ListPoliciesRequest,
                                   pb.ListPoliciesResponse)


class HealthStub:
    """The standard ``grpc.health.v1.Health`` service on a channel.

    ``Check(HealthCheckRequest(service=NAME), timeout=...)``: NAME is ``""``
    for the server, ``"mirage.v1.Planner"``, or a policy name; an unknown
    name fails with NOT_FOUND.
    """

    SERVICE = "/grpc.health.v1.Health/"

    def __init__(self, channel: grpc.Channel, protos: Protos) -> None:
        pb = protos.health
        self.Check = _unary(channel, self.SERVICE + "Check",
                            pb.HealthCheckRequest, pb.HealthCheckResponse)
        self.Watch = channel.unary_stream(
            self.SERVICE + "Watch",
            request_serializer=pb.HealthCheckRequest.SerializeToString,
            response_deserializer=pb.HealthCheckResponse.FromString)


def describe_error(error: grpc.RpcError) -> str:
    """``CODE: details`` of a failed call, e.g. ``INVALID_ARGUMENT: ...``."""
    if isinstance(error, grpc.Call):
        code = error.code()
        name = code.name if code is not None else "UNKNOWN"
        return f"{name}: {error.details()}"
    return str(error)
