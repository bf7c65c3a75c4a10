#!/bin/sh
# The config reader on a 100,000-key map and a 1,000,000-item list against libyaml's own parse of
# the same text in the same run (issue 17: under 1 s each in the release build).
set -eu
cd "$(dirname "$0")/.."
make -s build/bench_yaml
build/bench_yaml
