#!/usr/bin/env bash
# Runs every fuzz target (proptest, see tests/fuzz/harness.rs) for SECONDS per fuzz test (default
# 60) and prints how many cases each ran; a failure stops with the shrunk input, to be
# added as a regression test named after what it was.
#
#   scripts/fuzz.sh          # 60 s per fuzz test
#   scripts/fuzz.sh 600      # 10 minutes per fuzz test
#
# The same targets run in `cargo test` with a fixed seed and a few hundred to a few
# thousand cases each.
set -euo pipefail
cd "$(dirname "$0")/.."
secs=${1:-60}
export RLPATH_FUZZ_SECONDS=$secs
status=0
# Each crate's integration tests are one binary, `it`; a fuzz module is a filter on it.
for target in "rlpath-planners fuzz_map::" "rlpath-train fuzz_config::" \
              "rlpath-train fuzz_checkpoint::" "rlpath-train fuzz_state::"; do
  set -- $target
  echo "== $1 --test it $2 ($secs s per fuzz test)"
  rc=0
  out=$(cargo test -q -p "$1" --test it "$2" -- --nocapture --test-threads 1 2>&1) || rc=$?
  # libtest prints "test NAME ... " before a test's own lines: match anywhere in a line.
  grep -oE "fuzz [a-z_]+: .*|panicked.*|minimal failing input.*|test result.*" <<<"$out" || true
  if [ "$rc" != 0 ]; then
    status=1
    tail -40 <<<"$out"
  fi
done
exit $status
