#!/usr/bin/env bash
# `make bench`: builds and runs the benchmarks against the libraries in $BUILD.
#  - tests/bench/bench_nn.cpp: the nearest-neighbour engine vs brute force vs Debian's nanoflann
#    (the header is used here only, never in the product). Built with -DHAVE_RIDGE once core/ridge.c exists.
#  - any other tests/bench/bench_*.c: plain C programs linked like the tests.
#  - the fit on the Cortex-M4F image under QEMU: instructions per fit, time at 168 MHz.
#  - last, the acceptance corpus ($BUILD/corpus, tests/corpus/README.md): its tables and gates, then its
#    negatives at seeds 1-40 (the refusals' gate over 1,480 scenes: make corpus-negatives).
# Exits non-zero when a benchmark fails to build or reports a wrong result.
set -u
cd "$(dirname "$0")/../.." || exit 2
BUILD=${BUILD:-build}
out="$BUILD/bench"
mkdir -p "$out"
# The product's libraries, in the Makefile's order ($(LIBS)).
libs="$BUILD/libboard.a $BUILD/libsimcommon.a $BUILD/libscanio.a $BUILD/libsynth.a $BUILD/libhal.a $BUILD/libcore.a"
for l in $libs; do
    [ -f "$l" ] || { echo "bench: $l missing (run make first)" >&2; exit 2; }
done
pkgs="libmodbus libgpiod liblzf inih libmosquitto zlib jansson"
pkg_libs=$(pkg-config --libs $pkgs 2>/dev/null)
pkg_cflags=$(pkg-config --cflags $pkgs 2>/dev/null)
status=0

if [ ! -f /usr/include/nanoflann.hpp ]; then
    echo "bench: /usr/include/nanoflann.hpp missing: sudo apt-get install libnanoflann-dev" >&2
    status=1
else
    ridge_def=""
    [ -f core/ridge.c ] && ridge_def="-DHAVE_RIDGE"
    echo "== bench_nn"
    if ${CXX:-g++} -std=c++14 -iquote . -O2 -Wall -Wextra $ridge_def -o "$out/bench_nn" tests/bench/bench_nn.cpp \
        -Wl,--start-group $libs -Wl,--end-group $pkg_libs -lm; then
        "$out/bench_nn" || status=1
    else
        echo "bench: bench_nn did not build" >&2
        status=1
    fi
fi

for src in tests/bench/bench_*.c; do
    [ -f "$src" ] || continue
    name=$(basename "$src" .c)
    echo "== $name"
    if ${CC:-cc} -std=c11 -iquote . -O2 -g -D_DEFAULT_SOURCE $pkg_cflags -o "$out/$name" "$src" \
        -Wl,--start-group $libs -Wl,--end-group $pkg_libs -lm -lpthread; then
        "$out/$name" || status=1
    else
        echo "bench: $name did not build" >&2
        status=1
    fi
done
# The automatic fit on a Cortex-M4F (tests/target/check_target.sh --bench): instructions per fit under
# qemu-system-arm -icount and the time they take at 168 MHz, one instruction per cycle.
echo "== m4f_fit (Cortex-M4F image, qemu-system-arm -M mps2-an386 -icount shift=0)"
if command -v qemu-system-arm >/dev/null && command -v arm-none-eabi-gcc >/dev/null; then
    bash tests/target/check_target.sh "$BUILD" "${RAM_KIB:-256}" --bench | grep -E '^(target m4f|check-target)' || status=1
else
    echo "bench: m4f_fit needs qemu-system-arm and gcc-arm-none-eabi (make deps-test)" >&2
    status=1
fi
if [ -x "$BUILD/corpus" ]; then
    echo "== corpus"
    "$BUILD/corpus" --ridgefit "$BUILD/ridgefit" --csv "$out/corpus.csv" || status=1
    echo "== corpus negatives, seeds ${NEG_SEEDS:-1-40}"
    "$BUILD/corpus" --seeds "${NEG_SEEDS:-1-40}" --only neg_ --runs 1 --ridgefit "$BUILD/ridgefit" \
        --csv "$out/corpus_negatives.csv" || status=1
else
    echo "bench: $BUILD/corpus missing (make $BUILD/corpus)" >&2
    status=1
fi
exit $status
