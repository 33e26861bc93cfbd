// SPDX-License-Identifier: MIT
#pragma once
/// glibc returns freed memory at the top of its heap to the system as soon as more than the trim
/// threshold is free, and serves blocks above the mmap threshold with fresh mappings. Every neighbour
/// rebuild frees and reallocates its pair lists (megabytes at normal resolution), so a DEM run kept
/// giving pages back and faulting them in again, zeroed: 7–9 % of the normal genesis on 2 threads
/// (docs/performance.md, sixteenth session). demcal keeps its freed heap: a trim threshold of 1 GiB,
/// 64 MiB of top padding and the mmap threshold at glibc's largest, 32 MiB (which also stops glibc's
/// threshold from moving). The peak memory rose by 1–1.5 MB (54.1 -> 54.6-55.1 MB at normal).
/// Left as glibc has it where the user set any MALLOC_*_ variable or a glibc.malloc tunable, or without glibc.
namespace demcal::cli {

void keep_freed_heap_memory();

}  // namespace demcal::cli
