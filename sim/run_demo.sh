#!/usr/bin/env bash
# make run: ridge-board on 127.0.0.1 (a free port it picks and prints), ridge-sim replaying the shipped
# recorded CMM scan of the paper's test object into it over Modbus TCP, the inspection report, then the
# board stopped cleanly. Exit 0 when an inspection was made (pass, fail or indeterminate), non-zero when
# it could not be made. The scan was probed with a 0.5 mm ball reporting centre - r along z ("vertical").
set -u
B=${1:-build}
SCAN=sim/scans/replica_cmm_region.xyz
if [ ! -f "$SCAN" ]; then
    echo "run_demo: $SCAN is missing (the recorded scans ship with the synth work); nothing to replay" >&2
    exit 3
fi
tmp=$(mktemp -d)
board_pid=
cleanup() {
    if [ -n "$board_pid" ] && kill -0 "$board_pid" 2>/dev/null; then kill "$board_pid"; wait "$board_pid"; fi
    rm -rf "$tmp"
}
trap cleanup EXIT
"$B/ridge-board" --config board/ridge-board.conf --listen 127.0.0.1:0 >"$tmp/board.out" 2>"$tmp/board.err" &
board_pid=$!
# Wait for the board's own "listening on" line (it prints the port it bound), not for a fixed time.
port=
for _ in $(seq 1 500); do
    port=$(sed -n 's/^ridge-board: listening on .*:\([0-9][0-9]*\)$/\1/p' "$tmp/board.out")
    [ -n "$port" ] && break
    kill -0 "$board_pid" 2>/dev/null || break
    sleep 0.01
done
if [ -z "$port" ]; then
    echo "run_demo: ridge-board did not start:" >&2
    cat "$tmp/board.err" >&2
    exit 3
fi
echo "ridge-board listening on 127.0.0.1:$port; replaying $SCAN"
"$B/ridge-sim" --connect "127.0.0.1:$port" "$SCAN" --probe vertical --tip-r 0.5
rc=$?
kill "$board_pid"
wait "$board_pid"
board_rc=$?
board_pid=
echo "ridge-board stopped (status $board_rc):"
sed 's/^/  /' "$tmp/board.err"
case $rc in
    0|1|2) exit 0 ;;
    *) echo "run_demo: no inspection could be made (ridge-sim status $rc)" >&2; exit "$rc" ;;
esac
