#!/usr/bin/env bash
# Installs every Debian 12 package Mirage needs to build, test and benchmark.
# Idempotent: a no-op (no apt-get call at all) when everything is already installed.
set -euo pipefail

PACKAGES=(
  build-essential cmake ninja-build pkg-config git
  libabsl-dev libeigen3-dev libspdlog-dev libcli11-dev
  libprotobuf-dev protobuf-compiler libgrpc++-dev protobuf-compiler-grpc grpc-proto
  libcairo2-dev fonts-dejavu-core
  libgtest-dev libgmock-dev libbenchmark-dev
  clang-format openssl bc
  python3 python3-grpcio python3-protobuf
  # ROS 1: the bridge's ROS backend and mirage-ros-sim; roscore and rostopic for their test
  ros-core libroscpp-dev libsensor-msgs-dev libnav-msgs-dev libgeometry-msgs-dev
  python3-sensor-msgs python3-nav-msgs python3-geometry-msgs
)

missing=()
for p in "${PACKAGES[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep "install ok installed" >/dev/null; then
    missing+=("$p")
  fi
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "install_deps: all ${#PACKAGES[@]} packages present"
  exit 0
fi

echo "install_deps: installing ${missing[*]}"
SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
