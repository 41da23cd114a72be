#!/usr/bin/env bash
# Installs what kosmodyn needs from Debian's archive (Debian 12 "bookworm"), and nothing else.
# Skips apt entirely when every package is already present, so repeated runs are fast.
set -euo pipefail
PACKAGES=(
  build-essential cmake pkg-config git
  libeigen3-dev libsundials-dev libyaml-cpp-dev libcli11-dev libboost-dev
  libgtest-dev libgmock-dev libbenchmark-dev nlohmann-json3-dev librandom123-dev liberfa-dev
  libssl-dev
  python3 python3-dev pybind11-dev python3-numpy python3-matplotlib python3-pytest
)
missing=()
for p in "${PACKAGES[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  exit 0
fi
echo "kosmodyn: installing ${missing[*]}" >&2
SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
$SUDO apt-get update -qq
DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
