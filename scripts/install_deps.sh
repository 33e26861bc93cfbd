#!/usr/bin/env bash
# Installs the Debian packages demcal needs, only those that are missing.
set -euo pipefail
pkgs=(build-essential cmake git libeigen3-dev libceres-dev libnlopt-cxx-dev libhdf5-dev libcli11-dev
      libtomlplusplus-dev nlohmann-json3-dev libgtest-dev libbenchmark-dev libpng-dev
      pybind11-dev python3-dev python3-numpy libopenmpi-dev openmpi-bin
      libcairo2-dev fonts-dejavu-core)
missing=()
for p in "${pkgs[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "installing: ${missing[*]}"
  SUDO=""; [ "$(id -u)" -ne 0 ] && SUDO="sudo"
  $SUDO apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq "${missing[@]}" >/dev/null
fi
