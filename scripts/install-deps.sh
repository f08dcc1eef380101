#!/usr/bin/env bash
# Installs every Debian package interacttraj needs. Idempotent: packages already present are skipped,
# and nothing is fetched when everything is installed. Run as root (or with sudo available).
set -euo pipefail

PACKAGES=(
  build-essential cmake ninja-build pkg-config git
  libeigen3-dev libhdf5-dev libyaml-cpp-dev libgtest-dev libgmock-dev libbenchmark-dev
  libprotobuf-dev protobuf-compiler libsqlite3-dev libcurl4-openssl-dev nlohmann-json3-dev
  libcpp-httplib-dev libcli11-dev libgd-dev libexpat1-dev libproj-dev zlib1g-dev
  libtorch-dev libopenblas0-openmp libgloo-dev
  sumo sumo-tools
  python3-h5py python3-numpy python3-torch python3-matplotlib
  clang libclang-rt-14-dev
  wamerican wbritish
)

missing=()
for p in "${PACKAGES[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all ${#PACKAGES[@]} packages present"
  exit 0
fi

echo "install-deps: installing ${#missing[@]} missing package(s): ${missing[*]}"
SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
echo "install-deps: done"
