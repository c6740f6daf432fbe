#!/usr/bin/env bash
# The fuzz targets' committed corpus (tests/fuzz/corpus/NAME), replayed
# through each target linked with the ordinary build: every seed, and every
# input that once broke a parser, still parses or is refused with its
# invariants whole (make fuzz runs the same targets under libFuzzer).
set -euo pipefail
test_bin=${B21R_TEST_BIN:-build/test}
count=0
for corpus in tests/fuzz/corpus/*/; do
    name=$(basename "$corpus")
    replay=$test_bin/fuzz_replay_$name
    [ -x "$replay" ] || { echo "fuzz_corpus: $replay was not built" >&2; exit 1; }
    "$replay" "$corpus"
    count=$((count + 1))
done
[ $count -gt 0 ] || { echo "fuzz_corpus: no corpus under tests/fuzz/corpus" >&2; exit 1; }
echo "fuzz_corpus: $count targets replayed"
