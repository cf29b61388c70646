#!/usr/bin/env bash
# Runs every cargo-fuzz target of fuzz/ for SECONDS seconds each (default 60), seeded
# with the shipped inputs and the malformed-input corpus of tests/malformed/.
#
#   scripts/fuzz.sh [SECONDS] [TARGET...]
#
# Needs cargo-fuzz (installed here if missing, from crates.io) and a nightly toolchain:
# libFuzzer's coverage instrumentation uses -Z flags. The targets run without a
# sanitizer (`--sanitizer none`): the readers are safe Rust, so AddressSanitizer finds
# nothing that a panic would not, and costs about half the speed. Crashes land in
# fuzz/artifacts/TARGET/; each one should become a regression case in
# crates/autopark/tests/malformed.rs.
set -euo pipefail
cd "$(dirname "$0")/.."
SECONDS_EACH="${1:-60}"
shift || true
TARGETS=("$@")
if [ ${#TARGETS[@]} -eq 0 ]; then
  TARGETS=(scenario_toml pnml fll fcl tpcap_csv)
fi

if ! cargo fuzz --version >/dev/null 2>&1; then
  cargo install cargo-fuzz
fi
TOOLCHAIN=nightly
if ! rustup run nightly rustc --version >/dev/null 2>&1; then
  rustup toolchain install nightly --profile minimal || {
    echo "no nightly toolchain and none can be installed: cargo-fuzz cannot run here" >&2
    exit 2
  }
fi

# Seed corpora: the project's own good inputs plus the malformed corpus.
seed() {
  local target="$1"; shift
  local dir="fuzz/corpus/$target"
  mkdir -p "$dir"
  for f in "$@"; do
    [ -f "$f" ] && cp -f "$f" "$dir/" || true
  done
}
shopt -s nullglob
seed scenario_toml scenarios/*.toml tests/malformed/scenario/*
seed pnml fuzz/seeds/pnml/* tests/malformed/pnml/*
seed fll controllers/*.fll fuzz/seeds/fll/* tests/malformed/fll/*
seed fcl fuzz/seeds/fcl/* tests/malformed/fcl/*
seed tpcap_csv fuzz/seeds/tpcap_csv/* tests/malformed/tpcap/*

status=0
for t in "${TARGETS[@]}"; do
  echo "== $t: ${SECONDS_EACH} s"
  log="fuzz/$t.log"
  if cargo "+$TOOLCHAIN" fuzz run --sanitizer none "$t" "fuzz/corpus/$t" -- \
      -max_total_time="$SECONDS_EACH" -max_len=65536 -timeout=10 -print_final_stats=1 \
      >"$log" 2>&1; then
    echo "   no crash"
  else
    echo "   CRASH (see $log and fuzz/artifacts/$t/)"
    status=1
  fi
  grep -E "stat::number_of_executed_units|stat::average_exec_per_sec|stat::peak_rss_mb" "$log" | sed 's/^/   /' || true
done
exit $status
