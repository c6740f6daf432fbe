//! \file assert.hpp
//! FW_ASSERT: for programming errors only (a broken invariant, a bad argument
//! from our own code). Faults of the hardware, the link or the operator's input
//! are never asserted: they return a Status and are counted and reported.
#pragma once

#include "hal/panic.hpp"

#define FW_ASSERT(condition)                                                  \
    do {                                                                      \
        if (!(condition)) {                                                   \
            ::hal::panic_at(__FILE__, __LINE__, "assertion failed: " #condition); \
        }                                                                     \
    } while (false)
