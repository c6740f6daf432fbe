#!/usr/bin/env bash
# Runs every test binary (CppUTest) and every shell check, then prints one
# summary line, the last line of `make test`:
#   tests: N passed, N failed
# Exits non-zero when anything failed (or a binary crashed).
#
# Usage: tools/run-tests.sh TEST_BINARY... [-- SHELL_CHECK...]
set -uo pipefail

passed=0
failed=0
binaries=()
checks=()
seen_separator=0
for arg in "$@"; do
    if [ "$arg" = "--" ]; then seen_separator=1; continue; fi
    if [ $seen_separator -eq 0 ]; then binaries+=("$arg"); else checks+=("$arg"); fi
done

log_dir=${B21R_TEST_BIN:-build/test}/logs
mkdir -p "$log_dir"

for binary in "${binaries[@]}"; do
    name=$(basename "$binary")
    log="$log_dir/$name.log"
    "$binary" >"$log" 2>&1
    rc=$?
    # CppUTest ends with "OK (12 tests, 12 ran, ...)" or
    # "Errors (2 failures, 12 tests, 12 ran, ...)".
    summary=$(grep -aE '^(OK|Errors) \(' "$log" | tail -n 1)
    ran=$(sed -nE 's/.* ([0-9]+) ran.*/\1/p' <<<"$summary")
    failures=$(sed -nE 's/^Errors \(([0-9]+) failures?.*/\1/p' <<<"$summary")
    failures=${failures:-0}
    if [ -z "$ran" ]; then
        # No summary: the binary crashed or was killed. Count it as one failure.
        echo "FAIL $name: no CppUTest summary (exit $rc); see $log"
        tail -n 20 "$log"
        failed=$((failed + 1))
        continue
    fi
    passed=$((passed + ran - failures))
    failed=$((failed + failures))
    if [ "$failures" -gt 0 ] || [ $rc -ne 0 ]; then
        grep -aE -A4 'Failure in|error:' "$log" | head -n 60
        echo "FAIL $name: $failures of $ran failed (exit $rc); see $log"
        if [ "$failures" -eq 0 ]; then failed=$((failed + 1)); fi
    else
        echo "ok   $name: $ran tests"
    fi
done

for check in "${checks[@]}"; do
    name=$(basename "$check" .sh)
    log="$log_dir/$name.log"
    if "$check" >"$log" 2>&1; then
        passed=$((passed + 1))
        echo "ok   $name"
    else
        failed=$((failed + 1))
        echo "FAIL $name; see $log"
        tail -n 20 "$log"
    fi
done

echo "tests: $passed passed, $failed failed"
[ "$failed" -eq 0 ]
