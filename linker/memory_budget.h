/* memory_budget.h: the firmware's static memory budget, in one place.
 *
 * Read by two consumers, so it holds only plain #defines of integer
 * expressions:
 *   - linker/budget.ld.in, run through the C preprocessor by the Makefile:
 *     the link fails with a message when a section outgrows its budget;
 *   - hal/include/hal/static_memory.hpp: the same figures as constexpr, for
 *     static_assert next to each large buffer.
 *
 * Sections:
 *   .fw_static  the large buffers (vision frames and masks, histogram grids,
 *               serial and log rings), declared with FW_STATIC.
 *   .bss/.data  everything else that is static.
 * Total: every byte of static data the firmware owns (.data + .bss +
 * .fw_static), 2 MiB as the project's design asks.
 */
#ifndef B21R_LINKER_MEMORY_BUDGET_H
#define B21R_LINKER_MEMORY_BUDGET_H

#define FW_BUDGET_TOTAL_STATIC_BYTES (2 * 1024 * 1024)
/* The pools get 1.78 MiB (the navigator's grids and planner are most of
 * it); .data and .bss, about 120 KB today, share the last 224 KiB. */
#define FW_BUDGET_POOL_BYTES (1824 * 1024)
#define FW_BUDGET_DATA_BSS_BYTES (224 * 1024)

#endif
