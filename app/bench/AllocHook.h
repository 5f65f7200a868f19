#pragma once
// Heap accounting for benchmarks and allocation tests: this object replaces malloc/calloc/realloc/free (and
// with them operator new/delete and Eigen's allocations) in the executable it is linked into. Not counted:
// aligned_alloc/posix_memalign/memalign (over-aligned new), which neither the core nor Eigen uses here. Link
// it only into measuring executables (hppm-bench, tst_tracker), never into the app. Counting is off until
// enabled.

#include <cstddef>

namespace hppm::bench {

struct AllocCounters {
    long long allocations = 0;  // malloc/calloc/realloc calls while counting
    long long frees = 0;        // free calls while counting
    long long bytes = 0;        // bytes requested while counting
    long long live = 0;         // usable bytes allocated minus freed since reset (may be < 0: older blocks)
    long long peak = 0;         // maximum of live since reset, bytes
};

/// Zeroes the counters (live and peak restart at 0) and starts or stops counting. Single-threaded use.
void allocStart();
/// False in sanitizer builds, where ASan owns malloc and nothing is counted.
bool allocHookActive();
/// Stops counting and returns the counters since allocStart().
AllocCounters allocStop();

}  // namespace hppm::bench
