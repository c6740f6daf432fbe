#!/usr/bin/env bash
# tools/mover_sweep.py (make bench's crossing sweep) runs its 64 worlds with
# the built b21r-sim and reports each group: every run's JSON line is kept,
# the table names the four groups with their run counts, and a bad flag is
# refused by name.
set -euo pipefail
bin=${B21R_BIN:-build/bin}
out=$(mktemp -d /tmp/b21r-mover-sweep-XXXXXX)
trap 'rm -rf "$out"' EXIT
table=$(/usr/bin/python3 tools/mover_sweep.py --bin "$bin" --out "$out" 2>/dev/null)
runs=$(wc -l < "$out/runs.jsonl")
[ "$runs" -eq 64 ] || { echo "mover_sweep: $runs runs kept, not 64" >&2; exit 1; }
for row in "x4-bounce/best *36" "x4-bounce-fast/best *8" "x4.5-once/best *16" "x4.5-bounce/best *4"; do
    echo "$table" | grep -Eq "^$row " || { echo "mover_sweep: no row '$row' in:"; echo "$table"; exit 1; } >&2
done
if /usr/bin/python3 tools/mover_sweep.py --bin "$out/none" --out "$out" 2>"$out/err"; then
    echo "mover_sweep: a --bin without b21r-sim was accepted" >&2; exit 1
fi
grep -q -- "--bin $out/none" "$out/err" || { echo "mover_sweep: the refusal does not name --bin:" >&2; cat "$out/err" >&2; exit 1; }
echo "mover_sweep: 64 runs in 4 groups"
