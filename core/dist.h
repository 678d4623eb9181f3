// Hausdorff-type distances between a template point set T and a scan S held in bins:
// H(T,S) (paper eq. 3), M(T,S) (eq. 4; area-weighted when weights are given, approximating eq. 2),
// a trimmed M that ignores the worst fraction of template points, and the full D with the scan's
// footprint part. Every result equals a brute-force computation on the same points.
#ifndef CORE_DIST_H
#define CORE_DIST_H

#include <stdint.h> // uint32_t
#include "bins.h"   // bins
#include "err.h"    // core_err

typedef struct dist_stats {
    float H;      // max over template points of the nearest distance
    float M;      // (weighted) mean of the nearest distances
    float M_trim; // mean over the best (1 - trim) of template points; == M when trim == 0
    float rms;    // root mean square of the nearest distances (weighted like M)
    uint32_t m;   // template points evaluated
} dist_stats;

typedef struct dist_query {
    const float *x, *y, *z; // template points (m of them)
    const float *weight;    // per-point area weights, or NULL for the plain mean of eq. 4
    uint32_t m;
    float r_max;            // distance cap passed to bins_nearest (INFINITY: none)
    uint32_t *hints;        // m warm-start hints in/out, or NULL
    float trim;             // fraction in [0, 1) of the worst points left out of M_trim: the
                            // floor(trim * m) largest distances (ties at the threshold kept in index order)
    float *scratch;         // needed only when trim > 0: m floats, 2 m when weight != NULL
} dist_query;

// T -> S distances. The template points must be in the scan bins' frame (the cloud's stored,
// re-centred coordinates). M_trim is weighted like M. Sums are blocked and compensated (a few ulp).
// @retval CORE_OK
// @retval CORE_ERR_ARG    NULL pointers, trim outside [0, 1), trim > 0 without scratch, negative weight,
//                         all weights zero
// @retval CORE_ERR_NAN    a template coordinate or weight is NaN or infinite
// @retval CORE_ERR_EMPTY  m == 0 or the scan is empty (not built)
core_err dist_template_to_scan(const bins *scan, const dist_query *q, dist_stats *out);

// Directed Hausdorff H(A, B) from the points of A (arrays, na points) to the points of B (in bins):
// used for H(S_f, T) with the template in a bins of its own. Each query is warm-started from the
// previous point's nearest, so ordered A (scan order, grid order) is fastest.
// @retval CORE_OK / CORE_ERR_ARG (NULL) / CORE_ERR_EMPTY (na == 0 or b empty) / CORE_ERR_NAN
core_err dist_directed_max(const float *ax, const float *ay, const float *az, uint32_t na,
                           const bins *b, float *out_H);

#endif
