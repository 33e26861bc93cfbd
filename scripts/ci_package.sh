#!/usr/bin/env bash
# CI: the installable C++ package. Installs the build to a temporary prefix, then configures, builds
# and runs tests/consumer (find_package(demcal) against that prefix only; the source tree is not
# on its include path).
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build}
prefix=$(mktemp -d /tmp/demcal_prefix.XXXXXX)
consumer=$(mktemp -d /tmp/demcal_consumer.XXXXXX)
trap 'rm -rf "$prefix" "$consumer"' EXIT
cmake --install "$build" --prefix "$prefix" >/dev/null
test -f "$prefix/lib/cmake/demcal/demcalConfig.cmake"
test -f "$prefix/lib/cmake/demcal/demcalConfigVersion.cmake"
test -f "$prefix/include/dem/lab/uniaxial.hpp"
launcher=()
command -v ccache >/dev/null && launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache)
cmake -S tests/consumer -B "$consumer" -DCMAKE_BUILD_TYPE=Release -DCMAKE_PREFIX_PATH="$prefix" "${launcher[@]}" >/dev/null
cmake --build "$consumer" -j"$(nproc)" >/dev/null
"$consumer/consumer"
"$prefix/bin/demcal" --version
echo "ci_package: ok (installed to a temporary prefix, consumer built with find_package(demcal) and run)"
