#!/usr/bin/env bash
# Installs the Debian 12 packages swarmbuild builds and tests with, if any is missing.
# Idempotent: does nothing (and needs no network) when everything is already there.
set -euo pipefail

packages=(
  # toolchain
  g++ cmake make pkg-config clang-format clang-tidy
  # compiler cache: rebuilds, and fresh checkouts on a machine that built before (CMakeLists.txt)
  ccache
  # the five packages swarmbuild stands on
  libeigen3-dev libbox2d-dev libompl-dev libmrpt-poses-dev libmrpt-opengl-dev libmrpt-img-dev
  liblcm-dev liblcm-bin libglib2.0-dev
  # offscreen rendering for `render`: Mesa's EGL and its software rasteriser (no display)
  libegl-mesa0 libgl1-mesa-dri
  # videos for `animate` (ffmpeg encodes them; the tests read them back with ffprobe)
  ffmpeg
  # well-kept helpers: flags, JSON, formatting, Boost.Math distributions
  libcli11-dev nlohmann-json3-dev libfmt-dev libboost-dev
  # tests and benchmarks
  libgtest-dev libgmock-dev libbenchmark-dev libssl-dev
  # scripts (study tables and plots)
  python3
  python3-matplotlib python3-scipy
  # experiments (scripts/sweep.sh): the workflow engine, the results' statistics
  snakemake python3-yaml python3-pandas python3-statsmodels
  # the sweep's Slurm test (scripts/test_slurm.sh): a one-node cluster on this machine
  slurmctld slurmd slurm-client munge
)

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done
if [ ${#missing[@]} -eq 0 ]; then
  exit 0
fi

echo "swarmbuild: installing ${missing[*]}" >&2
sudo=()
if [ "$(id -u)" -ne 0 ]; then
  if command -v sudo >/dev/null; then sudo=(sudo); else
    echo "swarmbuild: need root (or sudo) to apt-get install: ${missing[*]}" >&2
    exit 1
  fi
fi
export DEBIAN_FRONTEND=noninteractive
"${sudo[@]}" apt-get update -qq
"${sudo[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}"
