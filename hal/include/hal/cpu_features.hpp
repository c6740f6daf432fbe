//! \file cpu_features.hpp
//! Which vector instructions the CPU runs, for the code that has a faster
//! path for them beside the portable one (the colour classes' SSSE3 kernel,
//! the planner's and the simulated camera's AVX2 loops). Every such path
//! gives the same results as the portable one; the tests run both.
//!
//! The answers come from the CPUID instruction by way of the compiler's
//! builtins (no operating system call), and are false on every CPU other
//! than x86-64.
#pragma once

namespace hal {

inline bool cpu_has_ssse3() {
#if defined(__x86_64__)
    __builtin_cpu_init();  // (a static initializer may ask before libgcc's own constructor has run)
    return __builtin_cpu_supports("ssse3") != 0;
#else
    return false;
#endif
}

inline bool cpu_has_avx2() {
#if defined(__x86_64__)
    __builtin_cpu_init();
    return __builtin_cpu_supports("avx2") != 0;
#else
    return false;
#endif
}

}  // namespace hal
