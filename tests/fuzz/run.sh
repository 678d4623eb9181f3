#!/usr/bin/env bash
# Builds one libFuzzer target per scan reader (clang, ASan + UBSan + libFuzzer) into $BUILD/fuzz and
# runs each for FUZZ_SECONDS on a work copy of its seed corpus (tests/fuzz/corpus/<name>, never
# modified). Fails on any crash, leak, timeout (hang) or out-of-memory; prints runs/s and executions.
# Usage: BUILD=build FUZZ_SECONDS=60 bash tests/fuzz/run.sh [target...]
set -u
cd "$(dirname "$0")/../.." || exit 2
BUILD=${BUILD:-build}
FUZZ_SECONDS=${FUZZ_SECONDS:-60}
out="$BUILD/fuzz"
targets=${*:-xyz csv ply pcd}
command -v clang >/dev/null || { echo "fuzz: clang not found (apt-get install clang)"; exit 2; }
mkdir -p "$out"
# The readers and their plumbing only: no core, no writers.
srcs="sim/scan_src.c sim/scan_read.c sim/scan_read_text.c sim/scan_read_ply.c sim/scan_read_pcd.c"
cflags="-std=c11 -g -O1 -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=all -D_DEFAULT_SOURCE \
 $(pkg-config --cflags liblzf 2>/dev/null)"
libs="$(pkg-config --libs liblzf 2>/dev/null || echo -llzf) -lm"
status=0
for t in $targets; do
    bin="$out/fuzz_$t"
    # shellcheck disable=SC2086
    if ! clang $cflags -o "$bin" "tests/fuzz/fuzz_$t.c" $srcs $libs; then
        echo "FAIL fuzz_$t: does not build"; status=1; continue
    fi
    work="$out/corpus_$t"
    rm -rf "$work" && mkdir -p "$work" "$out/artifacts"
    cp tests/fuzz/corpus/"$t"/* "$work"/
    dict=""
    [ -f "tests/fuzz/$t.dict" ] && dict="-dict=tests/fuzz/$t.dict"
    log="$out/fuzz_$t.log"
    # shellcheck disable=SC2086
    ASAN_OPTIONS=detect_leaks=1 "$bin" -max_total_time="$FUZZ_SECONDS" -rss_limit_mb=2048 -timeout=10 \
        -print_final_stats=1 -artifact_prefix="$out/artifacts/$t-" $dict "$work" >"$log" 2>&1
    rc=$?
    execs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log" | tail -1)
    rate=$(sed -n 's/^stat::average_exec_per_sec: *//p' "$log" | tail -1)
    if [ "$rc" -ne 0 ] || grep -qE 'ERROR: (AddressSanitizer|LeakSanitizer|libFuzzer)|runtime error|Timeout|out-of-memory' "$log"; then
        echo "FAIL fuzz_$t: exit $rc after ${execs:-?} executions; see $log and $out/artifacts/"
        grep -m5 -E 'ERROR|runtime error|Timeout|SUMMARY' "$log"
        status=1
    else
        echo "PASS fuzz_$t: ${FUZZ_SECONDS}s, ${execs:-?} executions, ${rate:-?} runs/s, corpus $(ls "$work" | wc -l) inputs"
    fi
done
exit $status
