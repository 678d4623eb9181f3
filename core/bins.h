// Static bins: a uniform 3D grid over a point set, the points permuted into cell order
// (counting sort; cell c holds points [cell_start[c], cell_start[c+1])), and exact nearest-neighbour
// queries over it. The grid never owns memory: the caller passes the point arrays (permuted in place)
// and the cell arrays, so the scan and a small template can each have a grid of its own size.
#ifndef CORE_BINS_H
#define CORE_BINS_H

#include <stdint.h> // uint32_t
#include "config.h" // BINS_CELLS_MAX, BINS_AXIS_MAX
#include "err.h"    // core_err

#define BINS_NO_HINT UINT32_MAX

typedef struct bins {
    float *x, *y, *z;      // the points, in cell order after bins_build
    uint32_t n;
    uint32_t *cell_start;  // cells + 1 entries
    uint32_t *cursor;      // build scratch, cells_max entries
    uint32_t cells_max;
    uint32_t nx, ny, nz;   // cells along each axis; nx * ny * nz <= cells_max
    float lo[3];           // grid corner (minimum)
    float cell;            // cell edge length
    float inv_cell;
} bins;

// Storage for a grid of `cells` cells, to declare static next to the points it indexes.
typedef struct bins_storage {
    uint32_t cell_start[BINS_CELLS_MAX + 1u];
    uint32_t cursor[BINS_CELLS_MAX];
} bins_storage;

// Builds the grid over n points: picks the cell size from the point density (a flat 2.5D scan gets
// cells sized for its area, not its volume), then permutes x, y, z into cell order.
// cell_size > 0 forces that cell size (grown if the cell count would exceed cells_max); 0 chooses.
// @retval CORE_OK
// @retval CORE_ERR_ARG    a NULL pointer, cells_max == 0, or cell_size < 0 / not finite
// @retval CORE_ERR_EMPTY  n == 0
// @retval CORE_ERR_NAN    a coordinate is not finite (checked before anything is permuted)
core_err bins_build(bins *b, float *x, float *y, float *z, uint32_t n,
                    uint32_t *cell_start, uint32_t *cursor, uint32_t cells_max, float cell_size);

// Distance from q to its nearest point, exact to float rounding for any finite q, however far away.
// r_max caps the search: when no point lies within r_max the result is r_max (bounded cost,
// robust to outliers); pass a non-finite or huge r_max for the plain nearest neighbour.
// hint (may be NULL): in, a point index believed to be near q (BINS_NO_HINT for none), used as the
// first upper bound (the paper's reuse between nearby p); out, the index of the nearest point found
// (unchanged when the result is capped).
float bins_nearest(const bins *b, float qx, float qy, float qz, float r_max, uint32_t *hint);

// Brute-force nearest distance over the same points, the oracle for tests and benchmarks.
float bins_nearest_brute(const bins *b, float qx, float qy, float qz);

#endif
