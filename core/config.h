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
// The paper's ridge: 11 profile control points, 20 rows along the trajectory.
#define RIDGE_PROFILE_CPS 11u
#define RIDGE_ROWS 20u
// Dense polyline of the (possibly tip-dilated) profile.
#ifndef RIDGE_PROFILE_SAMPLES_MAX
#define RIDGE_PROFILE_SAMPLES_MAX 257u
#endif

// Fit: parameters in the general form, stages per strategy, evaluations per fit, trace rows.
#define FIT_PARAMS_MAX 15u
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

_Static_assert(CLOUD_POINTS_MAX >= 1u && CLOUD_POINTS_MAX <= 16777216u,
               "indices and float-exact counts need CLOUD_POINTS_MAX <= 2^24");
_Static_assert(BINS_CELLS_MAX >= 1u, "the grid needs at least one cell");
_Static_assert((uint64_t)BINS_AXIS_MAX * BINS_AXIS_MAX * BINS_AXIS_MAX >= BINS_CELLS_MAX,
               "BINS_AXIS_MAX must allow BINS_CELLS_MAX cells");
_Static_assert(TEMPLATE_POINTS_DEFAULT <= TEMPLATE_POINTS_MAX, "default template count over capacity");
_Static_assert(RIDGE_PROFILE_SAMPLES_MAX >= 2u * RIDGE_PROFILE_CPS, "profile polyline too coarse");

#endif
