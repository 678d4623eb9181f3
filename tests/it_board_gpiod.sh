#!/usr/bin/env bash
# Goal: the libgpiod backend fails cleanly, naming the chip, when the chip does not exist, and the
# board then exits with an error instead of serving without its lines; "none" still works.
# Method: run ridge-board --gpio chip:NAME on a chip name that cannot exist here (and gpiochip0 when
# /dev has no gpiochip at all); check the exit status and the message.
cd "$(dirname "$0")/.." || exit 2
source tests/lib_it.sh
B=${BUILD:-build}
chips=(ridgefit_no_such_chip)
if ls /dev/gpiochip* >/dev/null 2>&1; then
    it_skip gpiod_gpiochip0_absent "this machine has /dev/gpiochip*: gpiochip0 may be real"
else
    chips+=(gpiochip0)
fi
for c in "${chips[@]}"; do
    out=$(timeout 10 "$B/ridge-board" --config board/ridge-board.conf --listen 127.0.0.1:0 --gpio "chip:$c" 2>&1 </dev/null)
    rc=$?
    if [ $rc -ge 1 ] && [ $rc -ne 124 ] && grep -q "cannot open GPIO chip '$c'" <<<"$out" && ! grep -q "listening on" <<<"$out"; then
        it_pass "gpiod_missing_chip_$c"
    else
        it_fail "gpiod_missing_chip_$c" "status $rc: $out"
    fi
done
out=$(timeout 10 "$B/ridge-board" --gpio "bogus:x" 2>&1 </dev/null); rc=$?
[ $rc -ge 1 ] && grep -q "unknown spec" <<<"$out" && it_pass gpio_bad_spec || it_fail gpio_bad_spec "status $rc: $out"
exit $it_failed
