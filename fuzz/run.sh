#!/usr/bin/env bash
# A bounded fuzzing run of every target: SECONDS each (default 60), seeded from fuzz/seeds/
# (the presets made small by seeds/make_case_seeds.py, and short real recordings).
# Needs the nightly toolchain and cargo-fuzz (`cargo install cargo-fuzz`). New corpus entries
# go to fuzz/corpus/ (not committed); a crash is saved under fuzz/artifacts/TARGET/ and ends
# the run with a non-zero exit: make it a regression test (a case goes to
# runner/tests/fuzz_regressions/, run by runner/tests/fuzz_regressions.rs), then fix it.
set -euo pipefail
cd "$(dirname "$0")"
seconds="${1:-60}"
for pair in case_validate:cases case_run:cases recording_read:recordings; do
    target="${pair%%:*}"
    seeds="seeds/${pair##*:}"
    mkdir -p "corpus/$target"
    echo "== $target, ${seconds} s"
    cargo +nightly fuzz run "$target" "corpus/$target" "$seeds" -- \
        -max_total_time="$seconds" -timeout=10 -rss_limit_mb=4096 -print_final_stats=1
done
