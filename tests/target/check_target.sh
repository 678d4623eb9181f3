#!/usr/bin/env bash
# make check-target [RAM_KIB=256]: the core on a Cortex-M4F, run. Builds a bare-metal image (startup,
# vector table, semihosting; tests/target/) with the shipped region scan in flash and the capacity
# profile tests/target/profile_m4f.h at the largest CLOUD_POINTS_MAX whose static RAM fits RAM_KIB,
# links it with a linker script that enforces the budget (and proves it: the same image must not link
# in one KiB less), runs the automatic fit under qemu-system-arm -M mps2-an386 -icount shift=0, and
# checks h and w against `ridgefit fit SCAN --json` on the host (1 um). Prints the points that fit at
# 128 KiB, 256 KiB, 512 KiB and 1 MiB.
# Usage: check_target.sh BUILD [RAM_KIB] [--bench]   (--bench: only build, run and report the cost)
# Env: CORE_SRC (the Makefile's list of core sources), TARGET_TIMEOUT (seconds for QEMU, default 600).
set -u
B=${1:-build}
ram_kib=${2:-256}
bench=0
[ "${3:-}" = "--bench" ] && bench=1
core_src=${CORE_SRC:-$(find core -name "*.c" | sort)}
scan_file=sim/scans/replica_cmm_region.xyz
stack_bytes=${TARGET_STACK_BYTES:-8192}
tol_mm=0.001
out=$B/target
mkdir -p "$out/obj"
fail=0
say_fail() { echo "check-target: FAIL: $*"; fail=1; }

for tool in arm-none-eabi-gcc qemu-system-arm; do
    command -v $tool >/dev/null || { echo "check-target: FAIL: $tool missing (make deps-test installs it)"; exit 1; }
done
for bin in "$B/ridgefit" "$B/tools/scan2c"; do
    [ -x "$bin" ] || { echo "check-target: FAIL: $bin missing (make check-target builds it)"; exit 1; }
done

cflags="-std=c11 -iquote . -O2 -g -ffreestanding -fno-math-errno -fno-tree-loop-distribute-patterns -ffp-contract=off
        -mcpu=cortex-m4 -mthumb -mfpu=fpv4-sp-d16 -mfloat-abi=hard
        -Wall -Wextra -Werror -Wshadow -Wdouble-promotion -Wconversion -Wstrict-prototypes -Wmissing-prototypes -Wvla"
profile_flags() { echo "-DCLOUD_POINTS_MAX=$1u -include tests/target/profile_m4f.h"; }
ldflags() { # $1 RAM KiB
    echo "-nostdlib -nostartfiles -T tests/target/m4f.ld -Wl,--defsym=RAM_KIB=$1 -Wl,--defsym=STACK_BYTES=$stack_bytes -Wl,--gc-sections"
}

# Static RAM of the profile at n points: the state main.c declares (.bss of main.o alone).
state_bytes() {
    arm-none-eabi-gcc $cflags -O0 $(profile_flags "$1") -c tests/target/main.c -o "$out/sizing.o" 2>/dev/null || { echo 0; return; }
    arm-none-eabi-size "$out/sizing.o" | awk 'NR==2{print $2 + $3}'
}
# A capacity of the profile at n points (MACRO as config.h and profile_m4f.h compute it).
profile_value() {
    local expr
    expr=$(printf '#include "core/config.h"\n%s\n' "$2" | arm-none-eabi-gcc -E -P $(profile_flags "$1") -I. - | tail -1)
    echo $(( $(echo "$expr" | sed 's/\([0-9]\)u/\1/g') ))
}
# The largest n whose state plus $2 bytes (the rest of the image) fits $1 KiB; 0 when none does.
# The linker pads between the sections (m4f.ld: .data and .bss to 4, .bss's end and .stack to 8) and
# between the objects' own aligned blocks, which the sizes of the objects leave out: ALIGN_SLACK bytes
# are kept for it (a state 16 bytes larger left one profile 8 bytes over the budget at link time).
ALIGN_SLACK=32
max_points() {
    # The scan store alone costs 12 bytes a point, so no more than budget / 12 fit.
    local budget=$(( $1 * 1024 - $2 - ALIGN_SLACK )) lo=0 hi mid size
    hi=$(( budget / 12 + 1 ))
    while [ $((hi - lo)) -gt 1 ]; do
        mid=$(( (lo + hi) / 2 ))
        size=$(state_bytes $mid)
        if [ "$size" -gt 0 ] && [ "$size" -le "$budget" ]; then lo=$mid; else hi=$mid; fi
    done
    echo $lo
}

# 1. The scan, as the host reads it, into flash.
"$B/tools/scan2c" "$scan_file" > "$out/scan_data.c" || { echo "check-target: FAIL: scan2c $scan_file"; exit 1; }

# 2. The harness (independent of the profile) and its own RAM: everything but main.c's state.
harness=""
for src in tests/target/startup.c tests/target/semihost.c tests/embedded/freestanding.c "$out/scan_data.c"; do
    o="$out/obj/$(basename "${src%.c}").o"
    arm-none-eabi-gcc $cflags -Itests/target -c "$src" -o "$o" || say_fail "compile of $src"
    harness="$harness $o"
done
[ "$fail" -eq 0 ] || exit 1
harness_ram=$(arm-none-eabi-size $harness | awk 'NR>1{s += $2 + $3} END{print s}')
rest=$((harness_ram + stack_bytes))

# 3. The profile at RAM_KIB, the core compiled for it, the link within the budget and not in less.
n=$(max_points "$ram_kib" "$rest")
[ "$n" -ge 64 ] || { echo "check-target: FAIL: not even 64 points fit in $ram_kib KiB"; exit 1; }
objs=$harness
for src in $core_src tests/target/main.c; do
    o="$out/obj/$(echo "${src%.c}" | tr / _).o"
    arm-none-eabi-gcc $cflags $(profile_flags "$n") -c "$src" -o "$o" || say_fail "compile of $src"
    objs="$objs $o"
done
[ "$fail" -eq 0 ] || exit 1
elf=$out/ridgefit-m4f.elf
if ! arm-none-eabi-gcc $cflags $(ldflags "$ram_kib") -o "$elf" $objs -lgcc 2>"$out/link.log"; then
    say_fail "the image does not link in $ram_kib KiB:"; sed 's/^/    /' "$out/link.log"; exit 1
fi
if arm-none-eabi-gcc $cflags $(ldflags $((ram_kib - 1))) -o "$out/over.elf" $objs -lgcc 2>"$out/over.log"; then
    say_fail "the image links in $((ram_kib - 1)) KiB too: the budget is not enforced or the profile is not the largest"
elif ! grep -q "region \`RAM' overflowed" "$out/over.log"; then
    say_fail "the link in $((ram_kib - 1)) KiB failed for another reason:"; sed 's/^/    /' "$out/over.log"
fi

# 4. The fit under QEMU, against the host's.
qemu_start=$(date +%s%N)
timeout "${TARGET_TIMEOUT:-600}" qemu-system-arm -M mps2-an386 -nographic -monitor none -serial none \
    -semihosting-config enable=on,target=native -icount shift=0 -kernel "$elf" > "$out/run.log" 2>&1
rc=$?
qemu_ms=$(( ($(date +%s%N) - qemu_start) / 1000000 ))
cat "$out/run.log"
[ "$rc" -eq 0 ] || say_fail "the image exited with status $rc (124: QEMU timed out)"
line=$(grep '^target m4f: h=' "$out/run.log")
field() { echo "$line" | tr ' ' '\n' | sed -n "s/^$1=//p"; }
host=$("$B/ridgefit" fit "$scan_file" --json)
# The first occurrence: the top-level (measured) h and w, not params' shape parameters, which come later.
json() { echo "$host" | grep -o "\"$1\": [-0-9.e+]*" | head -n 1 | sed 's/.*: //'; }
if [ -n "$line" ]; then
    for k in h w; do
        t=$(field $k) h=$(json $k)
        if awk -v a="$t" -v b="$h" -v tol="$tol_mm" 'BEGIN{d = a - b; if (d < 0) d = -d; exit !(d <= tol)}'; then
            echo "check-target: $k = $t on the M4F, $h on the host: within $tol_mm mm"
        else
            say_fail "$k = $t on the M4F, $h on the host (ridgefit fit $scan_file --json): more than $tol_mm mm apart"
        fi
    done
    echo "check-target: $(field evals) evaluations on the M4F, $(json evaluations) on the host"
    used=$(grep -o 'stack=[0-9]*/[0-9]*' "$out/run.log" | sed 's/stack=//')
    [ -n "$used" ] && [ "${used%/*}" -lt "${used#*/}" ] ||
        say_fail "the stack reached the end of its reserve ($used bytes): the state below it may be overwritten"
    insns=$(field insns)
    echo "check-target: the fit took $insns instructions: $(awk -v i="$insns" 'BEGIN{printf "%.0f", i / 168e3}') ms at 168 MHz" \
         "and one instruction per cycle (QEMU ran the image in $qemu_ms ms)"
else
    say_fail "no 'target m4f: h=' line in the output"
fi
[ "$bench" -eq 1 ] && exit $fail

# 5. The RAM table: points held at each budget with this profile.
echo "points the M4F profile holds (profile_m4f.h; static RAM includes the ${stack_bytes}-byte stack):"
printf '  %-8s %12s %14s %19s %12s\n' "RAM" "scan points" "FIT_SUBSET_MAX" "TEMPLATE_POINTS_MAX" "static RAM"
for kib in 128 256 512 1024; do
    p=$(max_points "$kib" "$rest")
    if [ "$p" -gt 0 ]; then
        printf '  %-8s %12s %14s %19s %12s\n' "$kib KiB" "$p" "$(profile_value "$p" FIT_SUBSET_MAX)" \
            "$(profile_value "$p" TEMPLATE_POINTS_MAX)" "$(( $(state_bytes "$p") + rest ))"
    else
        printf '  %-8s %12s\n' "$kib KiB" "none (the fit's fixed state does not fit)"
    fi
done
per_point() { echo $(( ($(state_bytes "$2") - $(state_bytes "$1")) / ($2 - $1) )); }
echo "  static RAM per scan point: $(per_point 1400 2000) bytes (1,300 to 2,048 points), $(per_point 2100 4000)" \
     "(to 4,096: the subset stops growing there), $(per_point 5000 30000) beyond (the scan store and its grid)"
[ "$fail" -eq 0 ] && echo "check-target: OK ($n points fit in $ram_kib KiB; the image ran the fit under QEMU and matched the host)"
exit $fail
