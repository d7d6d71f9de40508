#!/usr/bin/env bash
# Installs every Debian 12 package Mirage needs to build, test and benchmark (clang and its
# sanitizer and libFuzzer runtimes: the sanitize preset and the fuzzers).
# Idempotent: a no-op (no apt-get call at all) when everything is already installed.
set -euo pipefail

PACKAGES=(
  build-essential cmake ninja-build pkg-config git
  libabsl-dev libeigen3-dev libspdlog-dev libcli11-dev
  libprotobuf-dev protobuf-compiler libgrpc++-dev protobuf-compiler-grpc grpc-proto
  libcairo2-dev fonts-dejavu-core
  libmujoco-dev libqhull-dev  # libqhull-dev: the include path mujoco's CMake package names
  libgtest-dev libgmock-dev libbenchmark-dev
  clang-format openssl bc ccache curl
  clang libclang-rt-14-dev strace
  python3 python3-grpcio python3-protobuf
  # raw HTTP/2 frames for the deadline probe (tests/server/raw_deadline_probe.py)
  python3-hyperframe python3-hpack
  # ROS 1: the bridge's ROS backend and mirage-ros-sim; roscore and rostopic for their test
  ros-core libroscpp-dev libsensor-msgs-dev libnav-msgs-dev libgeometry-msgs-dev
  python3-sensor-msgs python3-nav-msgs python3-geometry-msgs
  # ROS 2 on DDS: Cyclone DDS and its IDL compiler (idlc, only recommended by -dev) for the
  # bridge's ROS 2 backend (robot_bridge/ros2, docs/design/ros2_backend.md)
  cyclonedds-dev cyclonedds-tools
  # and Fast DDS with its IDL generator (fastddsgen, Java) for the tests' ROS 2 peer on the other
  # DDS implementation (tests/robot_bridge/ros2_peer)
  libfastrtps-dev libfastcdr-dev fastddsgen
)
# The container test (tests/containers/containers_test.sh, docs/containers.md): podman and
# compose, and debootstrap for the base image; yamllint for the manifests. Installed with their
# recommended packages: podman needs netavark, aardvark-dns (compose's service names),
# slirp4netns, fuse-overlayfs and catatonit from them.
CONTAINER_PACKAGES=(podman buildah podman-compose runc debootstrap yamllint)

missing_of() {  # PACKAGE...: those not installed
  local p
  for p in "$@"; do
    if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep "install ok installed" >/dev/null; then
      echo "$p"
    fi
  done
}

mapfile -t missing < <(missing_of "${PACKAGES[@]}")
mapfile -t missing_containers < <(missing_of "${CONTAINER_PACKAGES[@]}")
total=$(( ${#PACKAGES[@]} + ${#CONTAINER_PACKAGES[@]} ))
if [ ${#missing[@]} -eq 0 ] && [ ${#missing_containers[@]} -eq 0 ]; then
  echo "install_deps: all $total packages present"
  exit 0
fi

echo "install_deps: installing $(echo "${missing[*]} ${missing_containers[*]}" | xargs)"
SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
if [ ${#missing[@]} -gt 0 ]; then
  $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi
if [ ${#missing_containers[@]} -gt 0 ]; then
  $SUDO apt-get install -y -qq "${missing_containers[@]}"
fi
