// Every compile-time capacity of the core, in one place, with the relations between them checked.
// Override any of them with -D on the compiler line; the _Static_asserts keep the set consistent.
#ifndef CORE_CONFIG_H
#define CORE_CONFIG_H

#include <stdint.h> // uint32_t

// Scan store: points held at once (x, y, z float each).
#ifndef CLOUD_POINTS_MAX
#define CLOUD_POINTS_MAX 65536u
#endif

// Uniform grid over the scan: cells at most, and cells along one axis at most.
#ifndef BINS_CELLS_MAX
#define BINS_CELLS_MAX 16384u
#endif
#ifndef BINS_AXIS_MAX
#define BINS_AXIS_MAX 1024u
#endif
// Points per occupied cell the grid aims at when it picks its cell size.
#ifndef BINS_POINTS_PER_CELL
#define BINS_POINTS_PER_CELL 3.0f
#endif

// Template: sampled points at most, and the paper's default count.
#ifndef TEMPLATE_POINTS_MAX
#define TEMPLATE_POINTS_MAX 4096u
#endif
#define TEMPLATE_POINTS_DEFAULT 1300u
// The ridge: 12 profile control points (the paper has 11; an even count puts the crest mid-span:
// core/ridge_profile.c), 20 rows along the trajectory.
#define RIDGE_PROFILE_CPS 12u
#define RIDGE_ROWS 20u
// Dense polyline of the (possibly tip-dilated) profile.
#ifndef RIDGE_PROFILE_SAMPLES_MAX
#define RIDGE_PROFILE_SAMPLES_MAX 257u
#endif

// Fit: parameters in the general form, stages per strategy, evaluations per fit, trace rows.
#define FIT_PARAMS_MAX 16u
#ifndef FIT_STAGES_MAX
#define FIT_STAGES_MAX 8u
#endif
#ifndef FIT_EVALS_MAX
#define FIT_EVALS_MAX 200000u
#endif
#ifndef FIT_TRACE_MAX
#define FIT_TRACE_MAX 256u
#endif
// Candidate ridges the automatic initialisation keeps and tries.
#ifndef FIT_CANDIDATES_MAX
#define FIT_CANDIDATES_MAX 8u
#endif

// Fit: scan points the initialisation and the footprint measure look at (a stratified subset of the
// scan), bins of the across-ridge height profile of the initialisation's angle scan, cells of the
// template's own grid (used once at the end for H(S_f, T)), and subset points a stage's footprint
// list holds (the subset points near the template, gathered when the pose has moved far).
#ifndef FIT_SUBSET_MAX
#define FIT_SUBSET_MAX 4096u
#endif
#ifndef FIT_PROFILE_BINS_MAX
#define FIT_PROFILE_BINS_MAX 256u
#endif
#ifndef FIT_TEMPLATE_CELLS_MAX
#define FIT_TEMPLATE_CELLS_MAX 2048u
#endif
#ifndef FIT_FOOTPRINT_MAX
#define FIT_FOOTPRINT_MAX 2048u
#endif
// Points of the fit's three work arrays (fit_state.wx, wy, wz): they hold the placed template during a
// fit and the subset's scratch during the initialisation, so they take the larger of the two, and a
// small target can hold a template of TEMPLATE_POINTS_DEFAULT points next to a larger subset.
#define FIT_WORK_POINTS_MAX (TEMPLATE_POINTS_MAX > FIT_SUBSET_MAX ? TEMPLATE_POINTS_MAX : FIT_SUBSET_MAX)

// The largest magnitude of a length or position the fit and the template take (mm, as the scan):
// 1 km, beyond any part or machine envelope. Squares of such lengths (1e12) summed over every
// template and profile sample stay far below FLT_MAX (3.4e38), so no float in the sampler or the
// fit's objective can overflow; a finite but larger value (e.g. a mistyped start) is refused.
#ifndef CORE_LENGTH_MAX
#define CORE_LENGTH_MAX 1.0e6f
#endif

_Static_assert(CLOUD_POINTS_MAX >= 1u && CLOUD_POINTS_MAX <= 16777216u,
               "indices and float-exact counts need CLOUD_POINTS_MAX <= 2^24");
_Static_assert(BINS_CELLS_MAX >= 1u, "the grid needs at least one cell");
_Static_assert((uint64_t)BINS_AXIS_MAX * BINS_AXIS_MAX * BINS_AXIS_MAX >= BINS_CELLS_MAX,
               "BINS_AXIS_MAX must allow BINS_CELLS_MAX cells");
_Static_assert(TEMPLATE_POINTS_DEFAULT <= TEMPLATE_POINTS_MAX, "default template count over capacity");
_Static_assert(RIDGE_PROFILE_SAMPLES_MAX >= 2u * RIDGE_PROFILE_CPS, "profile polyline too coarse");
_Static_assert(FIT_SUBSET_MAX >= 64u, "the fit's initialisation needs a subset of >= 64 points");
_Static_assert(FIT_PROFILE_BINS_MAX >= 16u, "the angle scan needs at least 16 profile bins");
_Static_assert(FIT_TEMPLATE_CELLS_MAX >= 1u, "the template grid needs at least one cell");
_Static_assert(FIT_FOOTPRINT_MAX >= 64u && FIT_FOOTPRINT_MAX <= FIT_SUBSET_MAX,
               "the footprint list holds subset points: 64 ..FIT_SUBSET_MAX");

#endif
