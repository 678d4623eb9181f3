#!/usr/bin/env bash
# Goal (issue 10, host side): results a metrologist can check. Full precision far from the machine's
# zero; the reported template rebuilt from the JSON reproduces the fit's M and H; two fits of one file
# print the same JSON apart from timing; a value without a finite number is null with status error;
# every binary names its version and commit; --csv writes the characteristic table.
# Method: `ridgefit synth` makes a noise-free cosine ridge (h 2.1, w 2.7) and a 20 um x 0.2 mm one;
# awk moves each file by 12 m, 10 m and 100 m in double (17 digits), so the true line is known
# exactly; the fits must meet h, w within 0.3 % of the truth, the axis point within 1 um of the
# moved true line, and equal the unmoved fit. Numbers are read from the one-line JSON with sed.
set -u
cd "$(dirname "$0")/.." || exit 2
. tests/lib_it.sh
B=${BUILD:-build}
bin=$B/ridgefit
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
[ -x "$bin" ] || { it_fail host_results_binary "$bin missing"; exit 1; }
vec() { grep -o "\"$2\": \[[^]]*\]" "$1" | head -1 | sed 's/^[^[]*\[//; s/\]$//' | tr -d ' '; }
# rel_near A B REL: |A - B| <= REL * |B|
rel_near() { awk -v a="$1" -v b="$2" -v r="$3" 'BEGIN { d = a - b; if (d < 0) d = -d; m = b < 0 ? -b : b
    exit !(a != "" && b != "" && d <= r * m) }'; }
# line_dist "X,Y,Z" "PX,PY,PZ" "DX,DY,DZ": distance of the point from the line through P along unit D
line_dist() { awk -v p="$1" -v q="$2" -v d="$3" 'BEGIN { split(p, a, ","); split(q, b, ","); split(d, u, ",")
    for (k = 1; k <= 3; k++) r[k] = a[k] - b[k]; t = r[1] * u[1] + r[2] * u[2] + r[3] * u[3]
    s = 0; for (k = 1; k <= 3; k++) { e = r[k] - t * u[k]; s += e * e }; printf "%.9g\n", sqrt(s) }'; }
shift_file() { awk -v dx="$3" -v dy="$4" -v dz="$5" '!/^#/ { printf "%.17g %.17g %.17g\n", $1 + dx, $2 + dy, $3 + dz }' "$1" >"$2"; }

# 1. A cosine ridge at the origin and 12 m away along every axis.
"$bin" synth --scanner ideal --profile cosine --h 2.1 --w 2.7 --step 0.2 --angle 30 --crop --out "$tmp/r.xyz" >/dev/null ||
    { it_fail precision_synth "synth failed"; exit 1; }
shift_file "$tmp/r.xyz" "$tmp/r12.xyz" 12000 -12000 12000
"$bin" fit "$tmp/r.xyz" --json >"$tmp/r.json"; rc0=$?
"$bin" fit "$tmp/r12.xyz" --json >"$tmp/r12.json"; rc=$?
d=$(line_dist "$(vec "$tmp/r12.json" axis_point)" "12000,-12000,12000" "0.86602540378443865,0.5,0")
if [ $rc0 = 0 ] && [ $rc = 0 ] && rel_near "$(json_num "$tmp/r12.json" h)" 2.1 0.003 &&
   rel_near "$(json_num "$tmp/r12.json" w)" 2.7 0.003 && near "$d" 0 0.001; then
    it_pass precision_12m_axis_on_line_hw
else
    it_fail precision_12m_axis_on_line_hw "rc $rc0/$rc, axis point $d mm off the line: $(cat "$tmp/r12.json")"
fi
# The same points 12 m away give the same fit: h, w, M to the last digit, the axis point moved by 12 m.
p0=$(vec "$tmp/r.json" axis_point) p12=$(vec "$tmp/r12.json" axis_point)
moved=$(awk -v a="$p0" -v b="$p12" 'BEGIN { split(a, x, ","); split(b, y, ",")
    printf "%.9g", sqrt((y[1] - x[1] - 12000) ^ 2 + (y[2] - x[2] + 12000) ^ 2 + (y[3] - x[3] - 12000) ^ 2) }')
if [ "$(json_num "$tmp/r.json" h)" = "$(json_num "$tmp/r12.json" h)" ] &&
   [ "$(json_num "$tmp/r.json" w)" = "$(json_num "$tmp/r12.json" w)" ] &&
   [ "$(json_num "$tmp/r.json" M)" = "$(json_num "$tmp/r12.json" M)" ] && near "$moved" 0 1e-6; then
    it_pass precision_12m_equals_origin
else
    it_fail precision_12m_equals_origin "moved by $moved: $(cat "$tmp/r.json" "$tmp/r12.json")"
fi

# 2. The issue's 20 um x 0.2 mm ridge, 10 m and 100 m from the origin.
"$bin" synth --scanner ideal --profile cosine --h 0.02 --w 0.2 --step 0.015 --angle 30 --crop-box 1.5,0.6 \
    --out "$tmp/t.xyz" >/dev/null || { it_fail precision_small_synth "synth failed"; exit 1; }
for D in 10000 100000; do
    dy=$(awk -v d=$D 'BEGIN { printf "%.17g", d * 0.7 }') dz=$(awk -v d=$D 'BEGIN { printf "%.17g", -d * 0.3 }')
    shift_file "$tmp/t.xyz" "$tmp/t$D.xyz" "$D" "$dy" "$dz"
    "$bin" fit "$tmp/t$D.xyz" --json >"$tmp/t$D.json"; rc=$?
    d=$(line_dist "$(vec "$tmp/t$D.json" axis_point)" "$D,$dy,$dz" "0.86602540378443865,0.5,0")
    if [ $rc = 0 ] && rel_near "$(json_num "$tmp/t$D.json" h)" 0.02 0.003 && rel_near "$(json_num "$tmp/t$D.json" w)" 0.2 0.003 &&
       near "$d" 0 0.001; then
        it_pass "precision_small_ridge_${D}mm"
    else
        it_fail "precision_small_ridge_${D}mm" "rc $rc, axis point $d mm off: $(cat "$tmp/t$D.json")"
    fi
done

# 3. Reproducible: two fits of one file print the same JSON apart from the timing.
untimed() { sed 's/"elapsed_ms": [-0-9.eE+]*//; s/"t_ms": [-0-9.eE+]*//g' "$1"; }
"$bin" fit "$tmp/r12.xyz" --json --trace >"$tmp/a.json"
"$bin" fit "$tmp/r12.xyz" --json --trace >"$tmp/b.json"
if [ -s "$tmp/a.json" ] && [ "$(untimed "$tmp/a.json")" = "$(untimed "$tmp/b.json")" ] && grep -q '"trace": \[' "$tmp/a.json"; then
    it_pass fit_json_reproducible
else
    it_fail fit_json_reproducible "$(diff <(untimed "$tmp/a.json") <(untimed "$tmp/b.json") | head -5)"
fi

# 4. The template rebuilt from the JSON gives the fit's M and H (surface and tip-dilated templates).
check_template() { # name scan json [fit options...]
    local name=$1 scan=$2 fj=$3; shift 3
    "$bin" fit "$scan" "$@" --json >"$fj" || { it_fail "$name" "fit failed: $(cat "$fj")"; return; }
    "$bin" template --from "$fj" --out "$tmp/T.xyz" --json >"$tmp/tj.json" || { it_fail "$name" "$(cat "$tmp/tj.json")"; return; }
    "$bin" distance --template "$tmp/T.xyz" --scan "$scan" --json >"$tmp/dj.json"
    local m=$(grep -o '"m": [0-9]*}' "$fj" | head -1 | sed 's/[^0-9]//g')
    if rel_near "$(json_num "$tmp/dj.json" M)" "$(json_num "$fj" M)" 1e-5 &&
       rel_near "$(json_num "$tmp/dj.json" H)" "$(json_num "$fj" H)" 1e-5 &&
       [ "$(json_num "$tmp/dj.json" template_points)" = "$m" ] && [ "$(json_num "$tmp/tj.json" points)" = "$m" ]; then
        it_pass "$name"
    else
        it_fail "$name" "fit M $(json_num "$fj" M) H $(json_num "$fj" H), rebuilt: $(cat "$tmp/dj.json")"
    fi
}
check_template template_rebuilds_M_H_12m "$tmp/r12.xyz" "$tmp/f1.json"
if [ -f sim/scans/replica_cmm_region.xyz ]; then
    check_template template_rebuilds_M_H_tip_vertical sim/scans/replica_cmm_region.xyz "$tmp/f2.json" --probe vertical --tip-r 0.5
    "$bin" template --from "$tmp/f2.json" --out "$tmp/T2.xyz" --m 500 >/dev/null
    [ "$(grep -vc '^#' "$tmp/T2.xyz")" = 500 ] && it_pass template_m_option || it_fail template_m_option "$(wc -l <"$tmp/T2.xyz") lines"
fi
# A ridge on a sphere of R 150 mm (its base curves across the ridge): the template the fit reports has
# a cross-curvature near the sphere's -1/R, and the one rebuilt from the JSON still gives M and H.
"$bin" synth --scanner ideal --profile cosine --h 1.5 --w 4 --step 0.4 --curved 150 --crop-box 20,20 \
    --out "$tmp/curved.xyz" >/dev/null || it_fail template_rebuilds_M_H_curved "synth failed"
check_template template_rebuilds_M_H_curved "$tmp/curved.xyz" "$tmp/f3.json"
k=$(grep -o '"k": [-0-9.eE+]*, "m"' "$tmp/f3.json" | sed 's/^"k": //; s/, "m"$//')
near "$k" -0.0066667 0.001 && it_pass fit_json_cross_curvature || it_fail fit_json_cross_curvature "params.k '$k', want -1/150"
"$bin" template --from "$tmp/nope.json" --out "$tmp/T3.xyz" --json >"$tmp/e.json"; rc=$?
printf '{"status": "ok", "h": 2}\n' >"$tmp/old.json"
"$bin" template --from "$tmp/old.json" --out "$tmp/T3.xyz" --json >"$tmp/e2.json"; rc2=$?
if [ $rc = 1 ] && grep -q '"status": "error"' "$tmp/e.json" && [ $rc2 = 1 ] && grep -q 'missing or invalid params' "$tmp/e2.json"; then
    it_pass template_bad_input
else
    it_fail template_bad_input "rc $rc/$rc2: $(cat "$tmp/e.json" "$tmp/e2.json")"
fi

# 5. No inf in JSON: a template point too far for single precision gives null and status error.
printf '0 0 0\n1e20 0 0\n' >"$tmp/far.xyz"
out=$("$bin" distance --template "$tmp/far.xyz" --scan "$tmp/r.xyz" --json); rc=$?
if [ $rc = 1 ] && echo "$out" | grep -q '"status": "error", "error": "no finite distance' && echo "$out" | grep -q '"H": null, "M": null'; then
    it_pass distance_nonfinite_is_null
else
    it_fail distance_nonfinite_is_null "rc $rc: $out"
fi

# 6. Versions: every binary's --version and every JSON's version/commit keys name the same build.
ver=$(cat VERSION)
ok=1
for x in ridgefit ridge-board ridge-sim; do
    v=$("$B/$x" --version) || ok=0
    case "$v" in "$x $ver (commit "*")") ;; *) ok=0; echo "  $x --version: $v" ;; esac
done
for sub in fit distance template info sweep synth log; do
    v=$("$bin" $sub --version) || ok=0
    case "$v" in "ridgefit $ver (commit "*")") ;; *) ok=0; echo "  ridgefit $sub --version: $v" ;; esac
done
commit=$("$bin" --version | sed -n 's/.*(commit \(.*\))$/\1/p')
for f in "$tmp/r.json" "$tmp/e.json" "$tmp/tj.json" "$tmp/dj.json"; do
    [ "$(json_str "$f" version)" = "$ver" ] && [ "$(json_str "$f" commit)" = "$commit" ] || { ok=0; echo "  $f: $(cat "$f")"; }
done
[ $ok = 1 ] && it_pass version_everywhere || it_fail version_everywhere "see above"

# 7. --csv: one row per characteristic, deviation = actual - nominal, QIF status words.
"$bin" fit "$tmp/r12.xyz" --h-nom 2.0 --h-tol 0.05 --w-nom 2.7 --w-tol -0.1,0.1 --csv "$tmp/c.csv" --json >"$tmp/c.json"; rc=$?
h=$(json_num "$tmp/c.json" h)
hrow=$(grep '^h,' "$tmp/c.csv"); wrow=$(grep '^w,' "$tmp/c.csv"); Mrow=$(grep '^M,' "$tmp/c.csv")
dev=$(echo "$hrow" | cut -d, -f4)
if [ $rc = 0 ] && [ "$(head -1 "$tmp/c.csv")" = "name,nominal,actual,deviation,lower_tol,upper_tol,U95,status" ] &&
   [ "$(wc -l <"$tmp/c.csv")" = 5 ] && [ "$(echo "$hrow" | cut -d, -f3)" = "$h" ] && near "$dev" "$(awk -v h="$h" 'BEGIN { printf "%.17g", h - 2.0 }')" 1e-7 &&
   [ "$(echo "$hrow" | cut -d, -f5,6,8)" = "-0.050000000000000003,0.050000000000000003,FAIL" ] &&
   [ "$(echo "$wrow" | cut -d, -f8)" = PASS ] && [ "$(echo "$Mrow" | cut -d, -f2,8)" = "0,NOT_ANALYZED" ] &&
   [ -n "$(json_num "$tmp/c.json" h_U95)" ] && [ "$(echo "$hrow" | cut -d, -f7)" = "$(json_num "$tmp/c.json" h_U95)" ] &&
   [ "$(echo "$wrow" | cut -d, -f7)" = "$(json_num "$tmp/c.json" w_U95)" ] &&
   grep -q '^H,0,' "$tmp/c.csv"; then
    it_pass fit_csv_characteristics
else
    it_fail fit_csv_characteristics "rc $rc h $h: $(cat "$tmp/c.csv")"
fi
exit $it_failed
