#!/usr/bin/env bash
# CI step for the MPI executor (docs/cluster.md): builds, then runs the MPI tests with mpirun on this
# machine only (--oversubscribe: more ranks than cores; --allow-run-as-root: CI containers run as
# root; loopback TCP and shared memory only). About a minute on 2 cores.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/build.sh
export OMPI_MCA_btl_tcp_if_include=lo OMPI_MCA_oob_tcp_if_include=lo
ctest --test-dir build --output-on-failure -R '^Mpi'
