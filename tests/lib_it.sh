# Helpers for the integration scripts (sourced): case reporting in the runner's format, free ports,
# and waiting for a condition without sleeping as synchronisation.
it_failed=0
it_pass() { echo "PASS $1"; }
it_fail() { echo "FAIL $1: $2"; it_failed=1; }
it_skip() { echo "SKIP $1: $2"; }
# it_check NAME COMMAND...: PASS when the command succeeds.
it_check() { local n=$1; shift; if "$@"; then it_pass "$n"; else it_fail "$n" "command failed: $*"; fi; }
# it_wait_for SECONDS COMMAND...: polls the command (every 20 ms) until it succeeds or time runs out.
it_wait_for() {
    local deadline=$(( $(date +%s%N) + $1 * 1000000000 )); shift
    while ! "$@" >/dev/null 2>&1; do
        [ "$(date +%s%N)" -lt "$deadline" ] || return 1
        sleep 0.02
    done
}
