// The scan store: appends with validation, then re-centres on the bounding box so stored
// coordinates are small and symmetric about 0 (uniform float precision across the part).
#include "cloud.h"  // cloud, cloud_append
#include "fmath.h"  // fm_isfinite

void cloud_reset(cloud *c) {
    if (!c) return;
    c->n = 0u;
    for (uint32_t k = 0u; k < 3u; k++) {
        c->origin[k] = 0.0f;
        c->bbox_min[k] = 0.0f;
        c->bbox_max[k] = 0.0f;
    }
}

core_err cloud_append(cloud *c, float x, float y, float z) {
    if (!c) return CORE_ERR_ARG;
    if (!fm_isfinite(x) || !fm_isfinite(y) || !fm_isfinite(z)) return CORE_ERR_NAN;
    if (c->n >= CLOUD_POINTS_MAX) return CORE_ERR_CAPACITY;
    // Subtracting the current origin keeps later appends (after a finalize) in the same frame.
    c->x[c->n] = x - c->origin[0];
    c->y[c->n] = y - c->origin[1];
    c->z[c->n] = z - c->origin[2];
    c->n++;
    return CORE_OK;
}

// Bounding box of the stored coordinates into lo, hi.
static void cloud_bbox(const cloud *c, float lo[3], float hi[3]) {
    lo[0] = hi[0] = c->x[0];
    lo[1] = hi[1] = c->y[0];
    lo[2] = hi[2] = c->z[0];
    for (uint32_t i = 1u; i < c->n; i++) {
        lo[0] = fm_minf(lo[0], c->x[i]);
        hi[0] = fm_maxf(hi[0], c->x[i]);
        lo[1] = fm_minf(lo[1], c->y[i]);
        hi[1] = fm_maxf(hi[1], c->y[i]);
        lo[2] = fm_minf(lo[2], c->z[i]);
        hi[2] = fm_maxf(hi[2], c->z[i]);
    }
}

core_err cloud_finalize(cloud *c) {
    if (!c) return CORE_ERR_ARG;
    if (c->n == 0u) return CORE_ERR_EMPTY;
    float lo[3], hi[3], mid[3];
    cloud_bbox(c, lo, hi);
    for (uint32_t k = 0u; k < 3u; k++) mid[k] = 0.5f * lo[k] + 0.5f * hi[k]; // no overflow near FLT_MAX
    for (uint32_t i = 0u; i < c->n; i++) {
        c->x[i] -= mid[0];
        c->y[i] -= mid[1];
        c->z[i] -= mid[2];
    }
    for (uint32_t k = 0u; k < 3u; k++) c->origin[k] += mid[k];
    // The box of what is actually stored (after rounding), not lo - mid, so it is exact.
    cloud_bbox(c, c->bbox_min, c->bbox_max);
    return CORE_OK;
}
