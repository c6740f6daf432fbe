#!/usr/bin/env bash
# An oversized FW_STATIC buffer must fail the firmware's link with the budget
# message (linker/budget.ld.in), and a buffer within budget must link.
# Run by make test with CXX and BUDGET_LD set.
set -euo pipefail
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cat > "$work/pool.cpp" <<'CPP'
#include "hal/static_memory.hpp"
FW_STATIC unsigned char g_pool[POOL_BYTES];
int main() { g_pool[POOL_BYTES - 1] = 1; return g_pool[0]; }
CPP
link() {
    "${CXX:-g++}" -std=c++17 -Ihal/include -Ilinker -DPOOL_BYTES="$1" "$work/pool.cpp" \
        -Wl,-T,"${BUDGET_LD:?}" -o "$work/pool" 2>"$work/err"
}
# 1 MiB fits the 1.5 MiB pool budget.
if ! link $((1024 * 1024)); then
    echo "budget_overflow: a 1 MiB pool failed to link:"; cat "$work/err"; exit 1
fi
# 2 MiB does not.
if link $((2 * 1024 * 1024)); then
    echo "budget_overflow: a 2 MiB pool linked; the budget is not enforced"; exit 1
fi
if ! grep -q "memory budget exceeded: .fw_static" "$work/err"; then
    echo "budget_overflow: the link failed without the budget message:"; cat "$work/err"; exit 1
fi
