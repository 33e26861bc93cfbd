#!/usr/bin/env bash
# Opens the XDMF sidecars of a small uniaxial, Brazilian and bending run with ParaView's own XDMF
# reader and checks them against the HDF5 (scripts/check_xdmf.py). Needs the Debian packages
# paraview (for pvbatch and its XDMF reader, ~440 MB: not in CI's install_deps.sh) and
# python3-h5py. Usage: scripts/check_xdmf.sh [build dir] [out dir]
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build}
out=${2:-$(mktemp -d)}
mkdir -p "$out"
py=$(command -v pvpython || command -v pvbatch || true)
if [ -z "$py" ]; then
  echo "check_xdmf: pvpython not found (apt-get install paraview python3-h5py)" >&2
  exit 2
fi
demcal="$build/cli/demcal"
small="--mix 'Light N' --pb-strength-mpa 10 --quiet --threads 1 --snapshots 5"
eval "$demcal simulate $small --width-mm 50 --height-mm 50 --target-particles 400 --h5 '$out/uniaxial.h5'" >/dev/null
eval "$demcal simulate $small --test brazilian --width-mm 50 --target-particles 400 --strain-rate-per-s 1 --h5 '$out/brazilian.h5'" >/dev/null
eval "$demcal simulate $small --test bending3 --shape prism --width-mm 200 --depth-mm 50 --height-mm 50 --target-particles 800 --h5 '$out/bending.h5'" >/dev/null
for run in uniaxial brazilian bending; do
  "$py" scripts/check_xdmf.py "$out/$run.xdmf"
done
echo "check_xdmf: all sidecars read by ParaView match their HDF5 ($out)"
