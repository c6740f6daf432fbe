//! \file heap_guard.hpp
//! No heap after initialisation (the firmware build's guard).
//!
//! heap_guard.cpp replaces the global operator new/delete and wraps the C
//! allocators (the link uses -Wl,--wrap=malloc,calloc,realloc,aligned_alloc,
//! posix_memalign). Before heap_lock() every allocation is allowed and counted:
//! start-up may use the heap (stdio buffers, locale). After it, in the abort
//! mode an allocation is a programming error: the guard panics with the
//! allocator's name and size, which stops the robot and ends the process. In
//! the count mode (soak runs, the simulator's zero-allocation benchmark) it is
//! allowed and counted. heap_lock() also switches off Eigen's run-time
//! allocation (EIGEN_RUNTIME_NO_MALLOC), so a dynamic-size Eigen type asserts.
//!
//! Not linked into test binaries: CppUTest installs its own operator new for
//! leak detection. Tests run a probe linked with this guard in a child process.
#pragma once

#include <cstdint>

namespace fw {

enum class HeapLockMode : unsigned char {
    abort_on_allocation,  //!< the robot: any allocation after init panics
    count_allocations,    //!< soak runs and benchmarks: count, do not stop
};

struct HeapStats {
    uint64_t allocations_before_lock;
    uint64_t allocations_after_lock;
    uint64_t bytes_after_lock;
    bool locked;
};

//! Ends the initialisation phase. Do every printf and locale warm-up first.
void heap_lock(HeapLockMode mode);

//! Re-allows allocation (shutdown: glibc's exit handlers may allocate).
void heap_unlock();

HeapStats heap_stats();

}  // namespace fw
