#!/bin/sh
# Benchmarks (not tests): each prints a time ratio against a peer measured in the same run.
set -eu
cd "$(dirname "$0")/.."
for b in bench/bench_*.sh; do
    [ -e "$b" ] || { echo "bench: no benchmarks yet"; exit 0; }
    echo "== $b"
    sh "$b"
done
