#!/bin/sh
# The KISS-ICP peer of bench/odometry_bench.cpp (docs/performance.md, "Lidar odometry ... beside
# KISS-ICP"): optional, never needed by CI or the build. Unpacks KISS-ICP (PRBonn/kiss-icp) and
# Sophus (strasdat/Sophus) outside the repository, reconfigures build/ with them and builds
# odometry_bench. Neither project's code is copied into semmap; the bench compiles KISS-ICP's
# cpp/kiss_icp core and pipeline sources from the tree given.
#
# Usage: bench/peers/kiss_icp.sh KISS_ICP_SRC SOPHUS_SRC
#   KISS_ICP_SRC, SOPHUS_SRC: source trees (the directory holding cpp/kiss_icp, and the one holding
#   sophus/se3.hpp), e.g. from `git clone https://github.com/PRBonn/kiss-icp` and
#   `git clone https://github.com/strasdat/Sophus`, or unpacked from bare mirrors with
#   `git --git-dir=MIRROR archive HEAD | tar -x -C DIR`. Measured with kiss-icp 4bd9a10 (2025-07-16)
#   and Sophus d0b7315 (2024-06-12).
# Needs Debian's libtbb-dev and robin-map-dev (TBB and tsl::robin_map for KISS-ICP); Eigen is
# semmap's own dependency. Sophus is used header-only with SOPHUS_USE_BASIC_LOGGING (no fmt).
set -eu
if [ $# -ne 2 ]; then
  echo "usage: $0 KISS_ICP_SRC SOPHUS_SRC" >&2
  exit 2
fi
kiss=$(cd "$1" && pwd)
sophus=$(cd "$2" && pwd)
[ -f "$kiss/cpp/kiss_icp/pipeline/KissICP.cpp" ] || { echo "$kiss: no cpp/kiss_icp/pipeline/KissICP.cpp" >&2; exit 2; }
[ -f "$sophus/sophus/se3.hpp" ] || { echo "$sophus: no sophus/se3.hpp" >&2; exit 2; }
if ! dpkg -s libtbb-dev robin-map-dev >/dev/null 2>&1; then
  apt-get install -y libtbb-dev robin-map-dev
fi
cd "$(dirname "$0")/../.."
flock /tmp/semmap-build.lock cmake -S . -B build -DSEMMAP_KISS_ICP_SOURCE="$kiss" -DSEMMAP_SOPHUS_INCLUDE_DIR="$sophus"
flock /tmp/semmap-build.lock cmake --build build --target odometry_bench -j2
echo "built build/bin/odometry_bench with the KISS-ICP peer; run: build/bin/odometry_bench"
