#!/usr/bin/env bash
# Installs semmap's build and test dependencies from Debian 12 packages.
# Non-interactive, without recommends; does nothing when everything is present.
set -euo pipefail

packages=(
  build-essential cmake pkg-config
  libfastrtps-dev libfastcdr-dev fastddsgen fastdds-tools
  libeigen3-dev libpcl-dev libceres-dev libopencv-dev
  libgtest-dev libgmock-dev libyaml-cpp-dev libnanoflann-dev libfftw3-dev
  libcli11-dev nlohmann-json3-dev zlib1g-dev liboctomap-dev
  cyclonedds-dev cyclonedds-tools  # the second DDS implementation of the interoperability test
  iproute2 procps openssl
  clang libclang-rt-14-dev  # libFuzzer for scripts/fuzz.sh
)

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "setup: all ${#packages[@]} packages present"
  exit 0
fi

if [ "$(id -u)" -ne 0 ]; then
  echo "setup: missing packages: ${missing[*]}" >&2
  echo "setup: run as root (or with sudo) to install them" >&2
  exit 1
fi

echo "setup: installing ${#missing[@]} packages: ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
apt-get update -qq
apt-get install -y -qq --no-install-recommends "${missing[@]}"
echo "setup: done"
