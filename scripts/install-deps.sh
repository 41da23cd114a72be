#!/usr/bin/env bash
# Installs what kosmodyn needs from Debian's archive (Debian 12 "bookworm"), and nothing else.
# Skips apt entirely when every package is already present, so repeated runs are fast.
# Usage: scripts/install-deps.sh [--main]
#   --main: only what the main job needs (the library, the CLI, the Python module for the plots);
#           not the test frameworks, the benchmark library or the browser of the browser test.
set -euo pipefail
main_only=0
if [ "${1:-}" = "--main" ]; then main_only=1; fi
PACKAGES=(
  build-essential cmake pkg-config git
  libeigen3-dev libsundials-dev libyaml-cpp-dev libcli11-dev libboost-dev
  nlohmann-json3-dev librandom123-dev liberfa-dev
  nettle-dev
  python3
  python3-dev pybind11-dev python3-numpy python3-matplotlib
)
if [ "$main_only" -eq 0 ]; then
  PACKAGES+=(libgtest-dev libgmock-dev libbenchmark-dev chromium chromium-driver python3-pytest)
  # Monte Carlo at scale (issue 17): the HDF5 campaign store and the h5py check of it; the MPI
  # engine (Open MPI); a real single-node Slurm (slurm-wlm, munge) for the job-array test.
  PACKAGES+=(libhdf5-dev python3-h5py openmpi-bin libopenmpi-dev slurm-wlm munge)
  # The hardening stage (tools/hardening.sh): Clang and its sanitizer/libFuzzer runtimes.
  PACKAGES+=(clang libclang-rt-14-dev)
fi
# The report's front end (report/) is an npm project; Node.js 20 and npm come with the machine
# image. Debian's nodejs/npm are taken only where no node/npm exists at all.
command -v node >/dev/null 2>&1 || PACKAGES+=(nodejs)
command -v npm >/dev/null 2>&1 || PACKAGES+=(npm)
missing=()
for p in "${PACKAGES[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -ne 0 ]; then
  echo "kosmodyn: installing ${missing[*]}" >&2
  SUDO=""
  if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
  $SUDO apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
fi

# The npm projects, each installed exactly as pinned in its package-lock.json (skipped when
# already up to date):
#   report/: uPlot (inlined into kosmodyn at build time) and playwright-core (browser test);
#   data/geomag/: the World Magnetic Model's coefficients (embedded into kosmodyn at build time)
#   and NOAA's test values (read by the tests).
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
for project in report data/geomag; do
  dir="$root/$project"
  if command -v npm >/dev/null 2>&1 && [ -f "$dir/package-lock.json" ]; then
    stamp="$dir/node_modules/.package-lock.json"
    if [ ! -f "$stamp" ] || [ "$dir/package-lock.json" -nt "$stamp" ]; then
      echo "kosmodyn: npm ci in $project/" >&2
      # Not fatal: kosmodyn builds without it; `kosmodyn report` (report/) or the field model
      # wmm (data/geomag/) then says what is missing, and their tests are skipped.
      (cd "$dir" && npm ci --no-audit --no-fund --loglevel=error >/dev/null) ||
        echo "kosmodyn: WARNING: npm ci in $project/ failed; see README (what needs it)" >&2
    fi
  fi
done
