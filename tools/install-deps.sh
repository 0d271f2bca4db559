#!/usr/bin/env bash
# Installs every Debian package trajsim builds, tests or renders with.
# Idempotent and quiet: packages already present are skipped. Needs root (or sudo).
#   tools/install-deps.sh [--slurm]   --slurm: also Slurm and munge, for a single-node
#                                     cluster (tools/slurm-local.sh, tools/slurm-test.sh; CI)
set -euo pipefail

packages=(
  build-essential cmake pkg-config
  libeigen3-dev            # planners: linear algebra
  libnlopt-cxx-dev         # planners: the B-spline time/jerk optimizer (SLSQP)
  coinor-libipopt-dev      # planners: the same, interior point (IPOPT with MUMPS)
  libmujoco-dev            # sim: physics (2.2.2 on Debian 12)
  liburdfdom-dev           # sim: URDF import
  libassimp-dev            # sim: mesh conversion for the URDF importer
  libosmesa6-dev           # sim: off-screen rendering
  libhdf5-dev              # sim: run.h5 recording (C++ API)
  libssl-dev               # sim: SHA-256 binding summary.json to run.h5, runs to their sweep
  libyaml-cpp-dev          # scenarios
  libcli11-dev             # the trajsim command line
  nlohmann-json3-dev       # summary.json, plan --json
  libgtest-dev libgmock-dev
  libbenchmark-dev         # bench/
  ffmpeg                   # video.mp4 encoding, ffprobe in tests
  gnuplot-nox              # plots
  chromium                 # tests: report.html opened headless (skipped when missing)
  clang libclang-rt-14-dev # tools/fuzz.sh: libFuzzer targets (fuzz/)
  clang-format             # tools/format-check.sh (.clang-format)
)
case "${1:-}" in
  --slurm) packages+=(slurm-wlm munge) ;;  # slurmctld, slurmd, sbatch; authentication
  "") ;;
  *)
    echo "install-deps: unknown option $1 (usage: tools/install-deps.sh [--slurm])" >&2
    exit 2
    ;;
esac

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all ${#packages[@]} packages present"
  exit 0
fi

sudo=""
[ "$(id -u)" -eq 0 ] || sudo="sudo"
echo "install-deps: installing ${#missing[@]} packages: ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
$sudo apt-get update -qq
$sudo apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
echo "install-deps: done"
