#!/usr/bin/env bash
# Runs every test binary (build/tests/test_*) and integration script (tests/it_*.sh), each under a
# time limit, and counts their PASS/FAIL/SKIP lines. A program that dies or overruns counts as a
# failure even if it printed no FAIL line. Ends with "N passed, N failed, N skipped".
set -u
cd "$(dirname "$0")/.." || exit 2
limit=${TEST_TIMEOUT:-600}
filter=${1:-}
pass=0 fail=0 skip=0
B=${BUILD:-build}
log=$B/test-logs
mkdir -p "$log"
run_one() {
    local name=$1; shift
    local out="$log/$name.log" rc
    timeout --kill-after=10 "$limit" "$@" >"$out" 2>&1 </dev/null
    rc=$?
    cat "$out"
    local p f s
    p=$(grep -c '^PASS ' "$out"); f=$(grep -c '^FAIL ' "$out"); s=$(grep -c '^SKIP ' "$out")
    pass=$((pass + p)); fail=$((fail + f)); skip=$((skip + s))
    if [ "$rc" -ne 0 ] && [ "$f" -eq 0 ]; then
        echo "FAIL $name: exited with status $rc (124 = timed out after ${limit}s)"
        fail=$((fail + 1))
    fi
    if [ "$p" -eq 0 ] && [ "$f" -eq 0 ] && [ "$s" -eq 0 ] && [ "$rc" -eq 0 ]; then
        echo "FAIL $name: reported no test case"
        fail=$((fail + 1))
    fi
}
for t in "$B"/tests/test_*; do
    [ -x "$t" ] || continue
    n=$(basename "$t")
    case "$n" in *"$filter"*) ;; *) continue ;; esac
    echo "== $n"
    run_one "$n" "$t"
done
for t in tests/it_*.sh; do
    [ -f "$t" ] || continue
    n=$(basename "$t" .sh)
    case "$n" in *"$filter"*) ;; *) continue ;; esac
    echo "== $n"
    run_one "$n" bash "$t"
done
echo "$pass passed, $fail failed, $skip skipped"
[ "$fail" -eq 0 ]
