#!/usr/bin/env bash
# Seeds every target's corpus from the repository's own files and runs each
# target in turn for SECONDS_PER_TARGET (default 60), then prints each
# target's execution count. libFuzzer runs in-process (no -jobs, whose
# worker log is one fixed file), so two runs of this script on different
# targets can share the folder, one per core. Needs a nightly toolchain and
# cargo-fuzz (`cargo +nightly install cargo-fuzz`). Crashes land in
# fuzz/artifacts/<target>/; keep each (minimised with `cargo +nightly fuzz
# tmin`) under tests/fixtures/fuzz-regressions/<target>/.
#
# FUZZ_TIMEOUT (default 10): seconds before one input counts as a hang;
# raise it when the run may be paused.
#
# usage: fuzz/run.sh [SECONDS_PER_TARGET] [TARGET...]
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
root=$(dirname "$here")
seconds=${1:-60}
# FUZZ_LEDGER: where to record the runs (a run from another worktree records
# into this one's ledger).
ledger=${FUZZ_LEDGER:-$here/ledger.tsv}
shift || true
targets=("$@")
if [ ${#targets[@]} -eq 0 ]; then
    targets=(fuzz_source fll fcl fis formula log_reader log_rows robot round_trip trajectory_row)
fi

seed() { # seed TARGET FILE...
    local dir="$here/corpus/$1"
    shift
    mkdir -p "$dir"
    for f in "$@"; do
        [ -f "$f" ] && cp -n "$f" "$dir/$(echo "$f" | sed "s|^$root/||; s|/|_|g")"
    done
    true
}

seed_all() {
    local fuzz fll fcl fis robots
    fuzz=$(find "$root/tests" "$root/rulesets" -name '*.fuzz' -not -path '*/fuzz-regressions/*')
    fll=$(find "$root/tests" "$root/rulesets" -name '*.fll' -not -path '*/fuzz-regressions/*')
    fcl=$(find "$root/tests" "$root/rulesets" -name '*.fcl' -not -path '*/fuzz-regressions/*')
    fis=$(find "$root/tests" "$root/rulesets" -name '*.fis' -not -path '*/fuzz-regressions/*')
    robots=$(find "$root/robots" -name '*.toml')
    # shellcheck disable=SC2086
    {
        seed fuzz_source $fuzz
        seed round_trip $fuzz
        seed fll $fll
        seed fcl $fcl
        seed fis $fis
        seed robot $robots
    }
    mkdir -p "$here/corpus/formula"
    local i=0
    for f in 'x' '1 - abs(x - 5) / 5' 'max(0, min(1, (x - 2) / 3)) * b' \
        'sin(x) ^ 2 + cos(b) % 3' '1 / (x - 5)' 'pow(x, 0.5) + atan2(b, x) - log10(x + 1)' \
        'lt(x, 5) * exp(-x) + round(b * 3) / 4' '-(-x) * 2e-1 + .5'; do
        printf '%s' "$f" >"$here/corpus/formula/seed$i"
        i=$((i + 1))
    done
    # Thirty rows: the reader's rules look at one row and the one before it,
    # and a longer seed only makes every execution slower (300 rows ran at a
    # tenth of the speed).
    local log="$here/corpus/log_reader/simulated-carpet.csv"
    if [ ! -f "$log" ]; then
        mkdir -p "$here/corpus/log_reader"
        (cd "$root" && CARGO_TARGET_DIR="$root/target" cargo run --quiet --release -p flexnav-cli -- \
            simulate --scenario carpet | head -31 >"$log") || true
    fi
    # A trajectory row is any 88 or 136 bytes (11 or 17 f64 bit patterns):
    # libFuzzer starts from nothing.
    mkdir -p "$here/corpus/trajectory_row"
    mkdir -p "$here/corpus/log_rows"
    [ -f "$log" ] && cp -n "$log" "$here/corpus/log_rows/"
    # Every kept regression case seeds its target too.
    for t in "${targets[@]}"; do
        [ -d "$root/tests/fixtures/fuzz-regressions/$t" ] &&
            seed "$t" $(find "$root/tests/fixtures/fuzz-regressions/$t" -type f)
    done
    true
}

# Per-target libFuzzer options: the dictionary of the target's language,
# and for the log reader a length that holds about a hundred rows.
options() {
    case $1 in
    fuzz_source | round_trip | formula) echo "-dict=$here/dict/fuzz.dict" ;;
    log_reader | log_rows) echo "-dict=$here/dict/log.dict -max_len=8192" ;;
    esac
}

seed_all
cd "$here"
mkdir -p logs
summary=()
for t in "${targets[@]}"; do
    echo "== $t for ${seconds}s"
    status=ok
    # No sanitizer: the workspace denies unsafe code, so AddressSanitizer
    # would guard only dependencies' internals, at a third of the speed;
    # panics, overflow checks (debug assertions stay on) and stack
    # overflows are caught without it.
    #
    # No comparison tracing either: it spent more than half of every
    # execution in the parsers' bounds checks, and a dictionary of the
    # languages' words (dict/) finds what it found. Measured on
    # fuzz_source, 150 s from the same corpus on each core: 243 k
    # executions reaching 6518 edges without it, 91 k reaching 6382 with
    # it (both corpora measured by the build with it, `-runs=0`).
    cargo +nightly fuzz run -s none --no-trace-compares "$t" "corpus/$t" -- \
        -max_total_time="$seconds" -timeout="${FUZZ_TIMEOUT:-10}" \
        -print_final_stats=1 $(options "$t") >"logs/$t.log" 2>&1 || status="FOUND (exit $?)"
    execs=$(grep -o 'stat::number_of_executed_units: *[0-9]*' "logs/$t.log" | grep -o '[0-9]*$' | tail -1)
    summary+=("$t: ${execs:-?} executions, $status")
    # The ledger is committed: the issue's execution counts add up over
    # sessions and machines, and the logs do not survive either.
    printf '%s\t%s\t%s\t%s\t%s\t%s\t%s\n' "$(date -u +%Y-%m-%dT%H:%MZ)" \
        "$(git -C "$root" rev-parse --short HEAD)" "$t" "$seconds" "${execs:-0}" "$status" \
        "edges, dictionary" >>"$ledger"
    echo "${summary[-1]}"
done
echo "== summary (logs in fuzz/logs/, crashes in fuzz/artifacts/)"
printf '%s\n' "${summary[@]}"
echo "== executions per target over every recorded run (fuzz/ledger.tsv)"
awk -F'\t' 'NR > 1 { n[$3] += $5 } END { for (t in n) printf "%s: %d\n", t, n[t] }' "$ledger" | sort
