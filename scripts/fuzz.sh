#!/usr/bin/env bash
# Runs the cargo-fuzz targets of fuzz/ one after the other, MINUTES each (default 5) or until
# RUNS executions (default 10 million, env RUNS), whichever comes first, niced (env NICE, default
# 15), one job each, and
# prints a line per target: executions, coverage, findings.
#
#   bash scripts/fuzz.sh            # every target, 5 minutes each
#   bash scripts/fuzz.sh 30 ground  # one target for 30 minutes
#
# Needs cargo-fuzz (`cargo install cargo-fuzz`) and, for AddressSanitizer, the nightly toolchain.
# Without nightly (the only toolchain on our machines is stable) it builds with the stable
# compiler in bootstrap mode (RUSTC_BOOTSTRAP=1, for cargo-fuzz's -Z flags) and no sanitizer
# (`-s none`): coverage-guided, panics and hangs found, memory errors not. Seeds are fuzz/corpus/<target>/seed-*; what libFuzzer adds there
# is ignored by git. SANITIZER=none skips AddressSanitizer on nightly too: the code is safe Rust,
# and it costs about half the speed and 15 times the memory. TRACE_COMPARES=0 builds without comparison tracing: the grammar target runs
# about twice as fast (2,400 against 1,000 executions/s here, 60 % of the time went to the
# comparison hooks) and, in 30 s from the seeds, reached more coverage; the vocabulary words
# it would find through those hooks are given as a libFuzzer dictionary instead, written from
# rules/default.ron (fuzz/logs/vocabulary.dict) for the grammar and ground targets. A crash or timeout lands in fuzz/artifacts/<target>/: replay it with
# `cargo +nightly fuzz run <target> <file>`, fix it, and add the input to a regular test.
set -euo pipefail
cd "$(dirname "$0")/../fuzz"

minutes=${1:-5}
shift || true
targets=("$@")
if [ ${#targets[@]} -eq 0 ]; then
    targets=(grammar ground rules ron_map geojson imdf osm)
fi

# Rule files and maps are larger than phrases.
max_len() {
    case $1 in
        grammar|ground) echo 1024 ;;
        rules) echo 32768 ;;
        *) echo 8192 ;;
    esac
}

# Seconds one input may take before it counts as a hang. A rule file is loaded in about a
# millisecond, but the rules, grammar and ground targets load the shipped rules (and ground builds
# an engine) on their first input, which takes longer under instrumentation on a busy machine.
timeout_of() {
    case $1 in
        rules|grammar|ground) echo 60 ;;
        *) echo 10 ;;
    esac
}

if rustup toolchain list 2>/dev/null | grep -q nightly; then
    fuzz=(cargo +nightly fuzz)
    sanitizer=(-s "${SANITIZER:-address}")
else
    export RUSTC_BOOTSTRAP=1
    fuzz=(cargo fuzz)
    sanitizer=(-s none)
fi
if [ "${TRACE_COMPARES:-1}" = 0 ]; then
    sanitizer+=(--no-trace-compares)
fi
nice -n "${NICE:-15}" "${fuzz[@]}" build -O "${sanitizer[@]}"
mkdir -p logs
# Every quoted phrase of the shipped rules, one dictionary entry each.
python3 - ../rules/default.ron >logs/vocabulary.dict <<'PY'
import re, sys
seen = set()
text = re.sub(r"//[^\n]*", "", open(sys.argv[1], encoding="utf-8").read())
for m in re.finditer(r'"([^"\\\n]*)"', text):
    w = m.group(1)
    if 1 < len(w) <= 40 and w not in seen and re.search(r"[a-z]", w):
        seen.add(w)
        print('"' + w.replace("\\", "\\\\").replace('"', '\\"') + '"')
PY
dict_of() {
    case $1 in
        grammar|ground) echo -dict=logs/vocabulary.dict ;;
    esac
}
printf '%-8s %12s %8s %8s %s\n' target execs cov ft findings
for t in "${targets[@]}"; do
    mkdir -p "corpus/$t"
    log="logs/$t.log"
    nice -n "${NICE:-15}" "${fuzz[@]}" run -O "${sanitizer[@]}" "$t" "corpus/$t" -- \
        -max_total_time=$((minutes * 60)) -runs="${RUNS:-10000000}" -timeout="$(timeout_of "$t")" -rss_limit_mb=2048 \
        -max_len="$(max_len "$t")" $(dict_of "$t") -print_final_stats=1 >"$log" 2>&1 || true
    execs=$(grep -o 'stat::number_of_executed_units: *[0-9]*' "$log" | grep -o '[0-9]*$' || echo '?')
    # A target that stopped at its first input has no status line: that must not end the script.
    last=$(grep -E '^#[0-9]+' "$log" | tail -1 || true)
    cov=$(sed -n 's/.* cov: \([0-9]*\).*/\1/p' <<<"$last")
    ft=$(sed -n 's/.* ft: \([0-9]*\).*/\1/p' <<<"$last")
    found=$(ls "artifacts/$t" 2>/dev/null | wc -l)
    printf '%-8s %12s %8s %8s %s\n' "$t" "${execs:-?}" "${cov:-?}" "${ft:-?}" "$found in artifacts/$t (log: fuzz/$log)"
done
