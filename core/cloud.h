// The scan store: a fixed-capacity set of points in structure-of-arrays form.
// The owner declares one `cloud` (static or global; it is about 770 KB at the default capacity)
// and the core never allocates. Coordinates are kept re-centred on their bounding box so they stay
// small: uniform float precision over the part, and an easy port to fixed point.
#ifndef CORE_CLOUD_H
#define CORE_CLOUD_H

#include <stdint.h> // uint32_t
#include "config.h" // CLOUD_POINTS_MAX
#include "err.h"    // core_err

typedef struct cloud {
    float x[CLOUD_POINTS_MAX]; // stored coordinates: scan frame minus `origin`
    float y[CLOUD_POINTS_MAX];
    float z[CLOUD_POINTS_MAX];
    uint32_t n;                // points held
    float origin[3];           // add to stored coordinates to get the scan's own frame
    float bbox_min[3];         // of the stored coordinates, valid after cloud_finalize
    float bbox_max[3];
} cloud;

// Empties the store (origin back to 0). Never fails.
void cloud_reset(cloud *c);

// Appends one point given in the scan's frame (stored as v - origin).
// @retval CORE_OK
// @retval CORE_ERR_ARG       c is NULL
// @retval CORE_ERR_NAN       a coordinate is NaN or infinite; nothing is stored
// @retval CORE_ERR_CAPACITY  the store already holds CLOUD_POINTS_MAX points; nothing is stored
core_err cloud_append(cloud *c, float x, float y, float z);

// Computes the bounding box and re-centres the stored points on its centre (origin moves to match),
// so stored |coordinates| <= half the extent. May be called again after more appends (each call
// re-rounds the stored values once: origin + stored == input to a few ulp of the input).
// @retval CORE_OK
// @retval CORE_ERR_ARG    c is NULL
// @retval CORE_ERR_EMPTY  no points
core_err cloud_finalize(cloud *c);

// Static RAM of the store per point at the configured capacity, for reports: 12 bytes. With the scan's
// grid (bins_storage, 2 bytes per point at the defaults) it is 14, and 15 with the optional safe
// radii (bins_attach_safe, 1 byte per point): see BINS_BYTES_PER_POINT in bins.h.
#define CLOUD_BYTES_PER_POINT (sizeof(float) * 3u)

#endif
