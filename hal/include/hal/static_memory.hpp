//! \file static_memory.hpp
//! Static allocation: the FW_STATIC section attribute and the budget figures.
//!
//! Every large buffer (a frame, a mask, a histogram grid, a ring) is declared
//! at namespace scope with FW_STATIC, so the linker places it in .fw_static,
//! counts it against linker/memory_budget.h and fails the link when the pools
//! outgrow their budget. Put a static_assert against kPoolBudget_bytes next to
//! each buffer type so an oversized type fails at compile time, with its name.
#pragma once

#include <cstddef>

#include "memory_budget.h"

// The section must hold only zero-initialised objects (it is NOLOAD). Test
// builds keep the attribute: the test binaries are linked without the budget
// script, so the section simply lands among the others.
#define FW_STATIC __attribute__((section(".fw_static")))

namespace hal {

constexpr size_t kTotalStaticBudget_bytes = FW_BUDGET_TOTAL_STATIC_BYTES;
constexpr size_t kPoolBudget_bytes = FW_BUDGET_POOL_BYTES;
constexpr size_t kDataBssBudget_bytes = FW_BUDGET_DATA_BSS_BYTES;

static_assert(kPoolBudget_bytes + kDataBssBudget_bytes <= kTotalStaticBudget_bytes,
              "the section budgets must fit in the total");

}  // namespace hal
