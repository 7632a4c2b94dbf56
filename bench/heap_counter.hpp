// Counts every heap allocation of the process (malloc, calloc, realloc, and operator new through them), so
// a benchmark can report allocations per step of what it times. Linked into a benchmark as
// heap_counter.cpp, which interposes glibc's malloc family (glibc supports replacing malloc, calloc,
// realloc and free in the executable; the aligned variants fall back to glibc's own and free() frees them).
#pragma once

namespace dmc::bench {
/// Allocations (malloc, calloc, realloc) since the process started.
long heapAllocations();
}  // namespace dmc::bench
