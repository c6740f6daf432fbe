#!/usr/bin/env bash
# make fuzz: runs each libFuzzer target for SECONDS from its corpus, one
# summary row each, then one line: "fuzz: N targets, N crashed".
#
# Usage: tools/run-fuzz.sh FUZZ_DIR SECONDS NAME...
#   FUZZ_DIR/fuzz_NAME        the target (built by make fuzz)
#   tests/fuzz/corpus/NAME    its committed seeds, copied into
#   FUZZ_DIR/corpus/NAME      the working corpus, which grows run by run
#   FUZZ_DIR/crashes/NAME/    what broke it (crash-*, leak-*, timeout-*), kept
#                             for a look: copy one into tests/fuzz/corpus/NAME
#                             once it is mended, and make test replays it
# Exits 1 when a target crashed or could not run, 2 on a usage error.
set -uo pipefail

if [ $# -lt 3 ]; then
    echo "usage: tools/run-fuzz.sh FUZZ_DIR SECONDS NAME..." >&2
    exit 2
fi
fuzz_dir=$1
seconds=$2
shift 2
# (0 would be libFuzzer's "no limit": make fuzz would never end.)
case $seconds in
    '' | *[!0-9]* | 0) echo "run-fuzz: FUZZ_SECONDS=$seconds: not a whole number of seconds, 1 or more" >&2; exit 2 ;;
esac

crashed=0
printf '%-14s %8s %10s %8s %8s  %s\n' target seconds executions coverage corpus result
for name in "$@"; do
    target=$fuzz_dir/fuzz_$name
    corpus=$fuzz_dir/corpus/$name
    crashes=$fuzz_dir/crashes/$name
    log=$fuzz_dir/logs/$name.log
    mkdir -p "$corpus" "$crashes" "$(dirname "$log")"
    if [ -d "tests/fuzz/corpus/$name" ]; then
        cp -n tests/fuzz/corpus/"$name"/* "$corpus"/ 2>/dev/null || true
    fi
    # What was there before this run (crashes/ keeps earlier findings).
    before=$(ls "$crashes" | wc -l)
    # -rss_limit_mb: the targets hold their buffers statically, as the
    # firmware does; anything near this is a leak.
    "$target" -max_total_time="$seconds" -print_final_stats=1 -rss_limit_mb=1024 \
        -artifact_prefix="$crashes/" "$corpus" >"$log" 2>&1
    rc=$?
    new_artifacts=$(( $(ls "$crashes" | wc -l) - before ))
    executions=$(sed -nE 's/^stat::number_of_executed_units: *([0-9]+).*/\1/p' "$log" | tail -n 1)
    coverage=$(grep -aoE 'cov: [0-9]+' "$log" | tail -n 1 | sed 's/cov: //')
    files=$(find "$corpus" -type f | wc -l)
    if [ $rc -eq 0 ]; then
        result=ok
    else
        if [ $new_artifacts -gt 0 ]; then
            result="CRASHED (exit $rc): $crashes/$(ls -t "$crashes" | head -n 1), log $log"
        else
            result="FAILED (exit $rc, no input kept: did it start?), log $log"
        fi
        crashed=$((crashed + 1))
        grep -aE 'ERROR|SUMMARY|panic|assert' "$log" | head -n 5
    fi
    printf '%-14s %8s %10s %8s %8s  %s\n' "$name" "$seconds" "${executions:-?}" "${coverage:-?}" "$files" "$result"
done
echo "fuzz: $# targets, $crashed crashed"
[ $crashed -eq 0 ]
