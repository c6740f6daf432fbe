#!/usr/bin/env bash
# Prints the static memory budget table of a linked binary: section, used,
# budget. The link itself enforces the budgets (linker/budget.ld.in); this is
# the table the Makefile shows after every link of the firmware.
#
# Usage: tools/budget-report.sh BINARY
set -euo pipefail
binary=${1:?usage: tools/budget-report.sh BINARY}
header="$(dirname "$0")/../linker/memory_budget.h"

# The budget figures are C expressions in memory_budget.h; let the shell's
# arithmetic evaluate them.
budget() {
    local expr
    expr=$(sed -n "s/^#define $1 (\(.*\))\$/\1/p" "$header")
    [ -n "$expr" ] || { echo "budget-report: $1 not found in $header" >&2; exit 1; }
    echo $(( expr ))
}
section() { size -A "$binary" | awk -v s="$1" '$1 == s { print $2; found=1 } END { if (!found) print 0 }'; }

data=$(section .data)
bss=$(section .bss)
pools=$(section .fw_static)
pool_budget=$(budget FW_BUDGET_POOL_BYTES)
data_bss_budget=$(budget FW_BUDGET_DATA_BSS_BYTES)
total_budget=$(budget FW_BUDGET_TOTAL_STATIC_BYTES)

row() { printf '  %-18s %10d %10d  %5.1f%%\n' "$1" "$2" "$3" "$(awk -v u="$2" -v b="$3" 'BEGIN { print 100 * u / b }')"; }
printf 'memory budget of %s (bytes):\n' "$(basename "$binary")"
printf '  %-18s %10s %10s  %6s\n' section used budget share
row ".fw_static (pools)" "$pools" "$pool_budget"
row ".data + .bss" "$((data + bss))" "$data_bss_budget"
row "total static" "$((data + bss + pools))" "$total_budget"
