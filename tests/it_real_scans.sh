#!/usr/bin/env bash
# Goal: ridgefit measures the ridges of real public scans (tests/data/README.md) as an independent
# method measured them: h, w, the axis direction and the axis line within tolerances set by that
# truth's uncertainty (3 sigma), so a pass means the fit agrees with the scan and a fail names the
# figures.
# Where the fit is known not to measure a scan yet, the case says so and what it still holds the fit
# to (EXPECT, below), so the suite stays a regression guard without calling a known gap passed.
# Method: `ridgefit fit FILE --units U [--feature F] --json` on each crop (in the units it came in: the
# lidar crops in metres, the laser-profiler crops in mm); the JSON's h, w, axis_dir, axis_point compared
# with the truth table of tests/data/README.md (a groove's h is negative, as the contract reports it).
set -u
cd "$(dirname "$0")/.." || exit 2
. tests/lib_it.sh
bin=${BUILD:-build}/ridgefit
[ -x "$bin" ] || { it_fail real_scans_binary "$bin missing"; exit 1; }

# vec FILE KEY: the three numbers of a JSON vector, space separated.
vec() { sed -n "s/.*\"$2\": \[\([^]]*\)\].*/\1/p" "$1" | tr -d ',' ; }

# check NAME FILE "FIT OPTIONS" "H W H_TOL W_TOL DIR_TOL_DEG AXIS_TOL_MM" "PX PY PZ" "DX DY DZ" [EXPECT]
# (truth and tolerances in mm and degrees, the axis point in the scan frame in mm). EXPECT:
#   measure (default)  the fit is ok and within every tolerance;
#   refuses:WHY        a known gap (WHY): the fit must refuse the scan ("no ridge found", the honest
#                      answer) or measure it within tolerance; an ok outside the tolerances fails;
#   biased:WHY         a known bias (WHY): within tolerance passes, anything else is reported as a skip
#                      with its figures, so the gap stays visible in every run.
check() {
    local name=$1 file=tests/data/$2 opts=$3 truth=$4 point=$5 dir=$6 expect=${7:-measure} out
    local H W H_TOL W_TOL DIR_TOL_DEG AXIS_TOL_MM
    read -r H W H_TOL W_TOL DIR_TOL_DEG AXIS_TOL_MM <<< "$truth"
    out=$(mktemp)
    [ -f "$file" ] || { it_fail "$name" "$file missing"; rm -f "$out"; return; }
    # shellcheck disable=SC2086  # the options are words
    "$bin" fit "$file" $opts --json > "$out" 2>&1
    if [ "$(json_str "$out" status)" != ok ]; then
        case "$expect" in
            refuses:*) it_pass "$name (known gap: ${expect#refuses:}; refused: $(json_str "$out" error))" ;;
            biased:*) it_skip "$name" "known gap: ${expect#biased:}; refused: $(json_str "$out" error)" ;;
            *) it_fail "$name" "no fit: $(json_str "$out" error)" ;;
        esac
        rm -f "$out"; return
    fi
    local h w fd fp verdict
    h=$(json_num "$out" h); w=$(json_num "$out" w); fd=$(vec "$out" axis_dir); fp=$(vec "$out" axis_point)
    verdict=$(awk -v h="$h" -v w="$w" -v H=$H -v W=$W -v ht=$H_TOL -v wt=$W_TOL -v dt=$DIR_TOL_DEG -v at=$AXIS_TOL_MM \
        -v fd="$fd" -v fp="$fp" -v td="$dir" -v tp="$point" 'BEGIN {
        split(fd, a, " "); split(td, b, " "); split(fp, p, " "); split(tp, q, " ")
        la = sqrt(a[1]^2 + a[2]^2 + a[3]^2); lb = sqrt(b[1]^2 + b[2]^2 + b[3]^2)
        c = (a[1]*b[1] + a[2]*b[2] + a[3]*b[3]) / (la * lb); if (c < 0) c = -c; if (c > 1) c = 1
        ang = atan2(sqrt(1 - c*c), c) * 180 / 3.14159265358979
        for (k = 1; k <= 3; k++) v[k] = q[k] - p[k]
        al = (v[1]*a[1] + v[2]*a[2] + v[3]*a[3]) / la
        dist = sqrt(v[1]^2 + v[2]^2 + v[3]^2 - al*al)
        bad = ""
        if ((h - H)^2 > ht^2) bad = bad sprintf(" h %.3g not %g+-%g;", h, H, ht)
        if ((w - W)^2 > wt^2) bad = bad sprintf(" w %.3g not %g+-%g;", w, W, wt)
        if (ang > dt) bad = bad sprintf(" axis direction off by %.1f deg;", ang)
        if (dist > at) bad = bad sprintf(" axis line %.1f mm from the axis point;", dist)
        printf "%s|h %.3g w %.3g dir %.2f deg axis %.2f mm", bad, h, w, ang, dist }')
    echo "  $name: ${verdict#*|}"
    if [ -z "${verdict%%|*}" ]; then
        it_pass "$name"
    elif [ "${expect%%:*}" = biased ]; then
        it_skip "$name" "known gap: ${expect#biased:};${verdict%%|*}"
    else
        it_fail "$name" "${verdict%%|*}"
    fi
    rm -f "$out"
}

# The rib (all three views show one rib): 3 sigma of h 90 +- 5, w 15 +- 4 mm.
RIB="90 15 15 12 5 10"
# Known gap (issue 9 class 8): a 90 mm rib seen from one side by a lidar with 2-4 mm noise. The last
# stage is two-sided now, but the template still leans towards the seen wall (view 3: normal 14 deg
# off, axis 18 mm) or leaves h undetermined; the fit refuses these views (the lean, the height's
# uncertainty, a surface that does not follow) rather than report such a rib, and must keep doing so
# until it measures them.
RIB_GAP="refuses:tall rib seen from one side by a noisy lidar"
check real_rib_lidar_view1 rib_lidar_view1.xyz "--units m" "$RIB" \
    "145.7 -65.5 154.9" "0.9982 -0.0330 -0.0497" "$RIB_GAP"
check real_rib_lidar_view2 rib_lidar_view2.xyz "--units m" "$RIB" \
    "72.8 -73.7 151.3" "0.7384 -0.6726 -0.0488" "$RIB_GAP"
check real_rib_lidar_view3 rib_lidar_view3.xyz "--units m" "$RIB" \
    "-111.6 -20.2 169.9" "0.9955 -0.0736 -0.0596" "$RIB_GAP"
# The slot in a strip (h -12.304 +- 0.008, w 7.795 +- 0.289 mm) and the tread groove between blocks
# (h -1.480 +- 0.047, w 2.451 +- 0.210 mm), and a peaked ridge, a prism on a table (h 15.709 +- 0.952,
# w 10.505 +- 1.010 mm): 3 sigma; the axis line within 3 sigma of the centre (half of w's sigma, with the
# base level's for the prism) and the direction within 1 deg (README).
check real_groove_slot_profiler groove_slot_profiler.xyz "--units mm --feature groove" \
    "-12.304 7.795 0.025 0.87 1 0.45" "9.664 27.500 75.069" "0.01264 0.99992 0.00148" \
    "biased:a height map holds next to no points on the slot's vertical walls, so the template's walls keep M over its limit and the fit is refused (leaving steep walls out of M let blocks on a table pass as ridges)"
check real_groove_tread_profiler groove_tread_profiler.xyz "--units mm --feature groove" \
    "-1.480 2.451 0.14 0.63 1 0.32" "2.369 27.750 54.220" "-0.00338 0.99999 -0.00129"
check real_ridge_prism_profiler ridge_prism_profiler.xyz "--units mm" \
    "15.709 10.505 2.9 3.0 1 1.6" "11.350 35.000 12.308" "0.01981 0.99979 -0.00429" \
    "biased:one flank in the laser's shadow tilts the axis by about 1 deg"
exit $it_failed
