#!/usr/bin/env bash
# Goal: `ridgefit distance` prints the contract's JSON with H and M equal to a brute-force computation
# on the same files, honours --repeat and --units m, and fails with a JSON error and non-zero status on
# bad options and unreadable files.
# Method: awk writes a 0.5 mm grid scan with a ridge and a template of points above it (both XYZ),
# and computes the brute-force H and M in double; the command's values must agree to 1e-5 mm.
set -u
cd "$(dirname "$0")/.." || exit 2
. tests/lib_it.sh
bin=${BUILD:-build}/ridgefit
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
[ -x "$bin" ] || { it_fail distance_binary "$bin missing"; exit 1; }

awk 'BEGIN { srand(7); for (i = 0; i < 80; i++) for (j = 0; j < 60; j++) {
        x = 0.5 * i + 100; y = 0.5 * j - 200; z = 2 * exp(-((y + 185) ^ 2) / 2.6) + 0.01 * (rand() - 0.5) + 50
        printf "%.6f %.6f %.6f\n", x, y, z } }' > "$tmp/scan.xyz"
awk 'BEGIN { srand(11); print "# template points"; for (k = 0; k < 300; k++) {
        x = 105 + 25 * rand(); y = -192 + 14 * rand(); z = 2 * exp(-((y + 185) ^ 2) / 2.9) + 50 + 0.4 * rand() - 0.1
        printf "%.6f %.6f %.6f\n", x, y, z } }' > "$tmp/tmpl.xyz"
# Brute force in double: for each template point the nearest scan point.
read -r want_H want_M < <(awk 'NR == FNR { if ($1 !~ /^#/) { sx[n] = $1; sy[n] = $2; sz[n] = $3; n++ } next }
    $1 !~ /^#/ { best = 1e300; for (i = 0; i < n; i++) { d = ($1 - sx[i]) ^ 2 + ($2 - sy[i]) ^ 2 + ($3 - sz[i]) ^ 2
        if (d < best) best = d } d = sqrt(best); s += d; m++; if (d > H) H = d }
    END { printf "%.9f %.9f\n", H, s / m }' "$tmp/scan.xyz" "$tmp/tmpl.xyz")


out=$("$bin" distance --template "$tmp/tmpl.xyz" --scan "$tmp/scan.xyz" --repeat 5 --json); rc=$?
H=$(echo "$out" | json_num /dev/stdin H); M=$(echo "$out" | json_num /dev/stdin M)
if [ $rc -eq 0 ] && near "$H" "$want_H" 1e-5 && near "$M" "$want_M" 1e-5 && echo "$out" | grep -q '"repeat": 5' \
    && echo "$out" | grep -q '"ns_per_eval": [0-9]' && echo "$out" | grep -q '"build_ns": [0-9]'; then
    it_pass distance_equals_brute_force
else
    it_fail distance_equals_brute_force "rc=$rc out=$out want H=$want_H M=$want_M"
fi

# The same files in metres with --units m: the same distances in mm.
awk '$1 !~ /^#/ { printf "%.9f %.9f %.9f\n", $1 / 1000, $2 / 1000, $3 / 1000 }' "$tmp/scan.xyz" > "$tmp/scan_m.xyz"
awk '$1 !~ /^#/ { printf "%.9f %.9f %.9f\n", $1 / 1000, $2 / 1000, $3 / 1000 }' "$tmp/tmpl.xyz" > "$tmp/tmpl_m.xyz"
out=$("$bin" distance --template "$tmp/tmpl_m.xyz" --scan "$tmp/scan_m.xyz" --units m --json); rc=$?
H=$(echo "$out" | json_num /dev/stdin H); M=$(echo "$out" | json_num /dev/stdin M)
if [ $rc -eq 0 ] && near "$H" "$want_H" 2e-5 && near "$M" "$want_M" 2e-5 && echo "$out" | grep -q '"repeat": 1'; then
    it_pass distance_units_m
else
    it_fail distance_units_m "rc=$rc out=$out want H=$want_H M=$want_M"
fi

# Errors: JSON with status error and a non-zero exit.
check_error() { # name expected-status args...
    local name=$1 want=$2; shift 2
    local o rc
    o=$("$bin" distance "$@" --json); rc=$?
    if [ $rc -eq "$want" ] && echo "$o" | grep -q '"status": "error"' && echo "$o" | grep -q '"error": "'; then
        it_pass "$name"
    else
        it_fail "$name" "rc=$rc (want $want) out=$o"
    fi
}
check_error distance_no_template 2 --scan "$tmp/scan.xyz"
check_error distance_no_scan 2 --template "$tmp/tmpl.xyz"
check_error distance_bad_repeat 2 --template "$tmp/tmpl.xyz" --scan "$tmp/scan.xyz" --repeat 0
check_error distance_bad_units 2 --template "$tmp/tmpl.xyz" --scan "$tmp/scan.xyz" --units inch
check_error distance_unknown_option 2 --template "$tmp/tmpl.xyz" --scan "$tmp/scan.xyz" --fast
check_error distance_missing_file 1 --template "$tmp/nope.xyz" --scan "$tmp/scan.xyz"
printf '1 2 3\n4 five 6\n' > "$tmp/bad.xyz"
check_error distance_bad_scan 1 --template "$tmp/tmpl.xyz" --scan "$tmp/bad.xyz"
exit $it_failed
