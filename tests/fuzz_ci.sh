#!/bin/sh
# The CI's seeded fuzz run: `sh tests/fuzz_ci.sh [SECONDS]` from the repository root (default 60 s, seed 1).
# Exit status 0 when libFuzzer found no oracle violation, crash, sanitizer report or unit slower than 10 s
# (make fuzz's timeout=10: the input is kept as build/fuzz/timeout-*).
set -eu
seconds=${1:-60}
make fuzz seconds="$seconds" seed=1
