#!/usr/bin/env bash
# The dependency rule: app/ and drivers/ never include operating-system headers
# and never reach into firmware/ or a HAL implementation; only hal/<impl>/
# touches devices and the clock. A grep gate, so a slip fails make test.
set -euo pipefail
os_headers='termios\.h|linux/|sys/|unistd\.h|fcntl\.h|poll\.h|pty\.h|time\.h|ctime|signal\.h|csignal|pthread\.h|thread>|chrono>|fstream>|dirent\.h'
status=0
if hits=$(grep -rnE "^[[:space:]]*#[[:space:]]*include[[:space:]]*[<\"]($os_headers)" app drivers 2>/dev/null); then
    echo "layering: app/ or drivers/ include an operating-system header:"; echo "$hits"; status=1
fi
if hits=$(grep -rnE '^[[:space:]]*#[[:space:]]*include[[:space:]]*"(firmware/|hal/linux/|hal/sim/|tests/)' app drivers hal 2>/dev/null); then
    echo "layering: a lower layer includes firmware, a HAL implementation or tests:"; echo "$hits"; status=1
fi
# No heap in the portable layers: no std containers that allocate, no new.
# Comment lines are skipped; heap_guard.cpp is the one file that must name
# the allocators, to trap them.
if hits=$(grep -rnE 'std::(vector|string|map|list|deque|function|unique_ptr|shared_ptr)|\bnew [A-Za-z_]|\bmalloc\(|MatrixX|VectorX' \
            app drivers firmware hal/include 2>/dev/null \
          | grep -vE '^[^:]+:[0-9]+:[[:space:]]*(//|/?\*)' | grep -v '^firmware/heap_guard\.cpp:'); then
    echo "layering: heap-allocating code in app/, drivers/, firmware/ or the HAL interface:"; echo "$hits"; status=1
fi
exit $status
