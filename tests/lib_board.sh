# Helpers for the board integration scripts (sourced after lib_it.sh): start ridge-board on a free
# loopback port and wait for its own "listening on" line, stop it, and clean up every process started
# here (by PID) and the scratch directory on exit.
B=${BUILD:-build}
T=$(mktemp -d)
started_pids=()
lb_cleanup() {
    local p
    for p in "${started_pids[@]}"; do kill "$p" 2>/dev/null; done
    for p in "${started_pids[@]}"; do wait "$p" 2>/dev/null; done
    rm -rf "$T"
}
trap lb_cleanup EXIT
# board_start [ridge-board options...]: sets BOARD_PID, BOARD_PORT, BOARD_LOG (stderr file).
board_start() {
    local tag=$RANDOM
    BOARD_LOG=$T/board.$tag.err
    BOARD_STDOUT=$T/board.$tag.out
    "$B/ridge-board" "$@" >"$BOARD_STDOUT" 2>"$BOARD_LOG" &
    BOARD_PID=$!
    started_pids+=("$BOARD_PID")
    it_wait_for 10 grep -Eq "listening on|serving Modbus RTU" "$BOARD_STDOUT" || { cat "$BOARD_LOG"; return 1; }
    BOARD_PORT=$(sed -n 's/^ridge-board: listening on .*:\([0-9][0-9]*\)$/\1/p' "$BOARD_STDOUT")
}
# board_stop: SIGTERM, then the exit status (0 expected) in BOARD_RC.
board_stop() {
    kill "$BOARD_PID" 2>/dev/null
    wait "$BOARD_PID"
    BOARD_RC=$?
}
# board_answers: the board still serves the identity block (mbpoll, a third-party client).
board_answers() { mbpoll -m tcp -p "$BOARD_PORT" -0 -r 0 -c 2 -1 -q 127.0.0.1 2>/dev/null | grep -q '0x5246\|21062'; }
