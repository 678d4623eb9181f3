// Static bins: a uniform 3D grid over a point set, the points permuted into cell order
// (counting sort; cell c holds points [cell_start[c], cell_start[c+1])), and exact nearest-neighbour
// queries over it. The grid never owns memory: the caller passes the point arrays (permuted in place)
// and the cell arrays, so the scan and a small template can each have a grid of its own size.
#ifndef CORE_BINS_H
#define CORE_BINS_H

#include <stdint.h> // uint32_t
#include "cloud.h"  // cloud
#include "config.h" // BINS_CELLS_MAX, BINS_AXIS_MAX, CLOUD_POINTS_MAX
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
    float cell[3];         // cell edge along each axis: a cube, except a flat set's single thin layer
    float inv_cell[3];
    float slack;           // rounding margin added to cell boxes so pruning never drops the nearest point
    uint32_t block;        // 1: flat along z (one layer), >= 2 cells along x and y, n >= 8: queries
                           // take the 2 x 2 block path of bins_nearest; 0: the general search only
    const uint8_t *safe;   // per-point safe radii in safe_unit steps (bins_attach_safe), or NULL
    float safe_unit;
} bins;

// Cell index along one axis (as bins_build files a point) for grid coordinate g (already (v - lo) / cell), clamped to [0, n).
static inline uint32_t bins_axis_index(float g, uint32_t n) {
    if (!(g > 0.0f)) return 0u; // also catches NaN
    if (g >= (float)n) return n - 1u;
    uint32_t i = (uint32_t)g;
    return i < n ? i : n - 1u;
}

// Storage for a grid of `cells` cells, to declare static next to the points it indexes.
// At the defaults this is 128 KB, 2 bytes per scan point at CLOUD_POINTS_MAX: with the cloud's 12,
// the scan costs BINS_BYTES_PER_POINT = 14 bytes of static RAM per point, all in.
typedef struct bins_storage {
    uint32_t cell_start[BINS_CELLS_MAX + 1u];
    uint32_t cursor[BINS_CELLS_MAX];
} bins_storage;

#define BINS_STORAGE_BYTES ((2u * BINS_CELLS_MAX + 1u) * 4u)
#define BINS_BYTES_PER_POINT (12u + (BINS_STORAGE_BYTES + CLOUD_POINTS_MAX - 1u) / CLOUD_POINTS_MAX)

// Builds the grid over n points: picks the cell size from the point density, about
// BINS_POINTS_PER_CELL points per occupied cell (a line by its length; a flat 2.5D set, thinner than
// 8 such cells, by its area, with a single layer of cells across its thin axis: columns; otherwise by
// volume), then permutes x, y, z into cell order (in place, American-flag counting sort, <= 2n swaps).
// When a few stray points stretch the box (the bulk of the points, all but 1 % at each end of an
// axis, spans less than half of it), the density rule takes the bulk's extents, and along each axis
// so stretched the grid covers the bulk only: the points beyond it go to the outermost cells, which
// reach out to infinity. The surface's cells keep a few points each however far the strays lie.
// cell_size > 0 forces cubic cells of that size (grown if the cell count would exceed cells_max); 0 chooses.
// The cell is grown (x1.05 steps) until nx*ny*nz <= cells_max and every axis <= BINS_AXIS_MAX.
// Any point set works: one point, all coincident, a line or a plane give a grid of the right shape.
// cell_start needs cells_max + 1 entries, cursor cells_max; b keeps pointers to all five arrays,
// so they must outlive it. On an error nothing has been permuted.
// @retval CORE_OK
// @retval CORE_ERR_ARG    a NULL pointer, cells_max == 0, or cell_size < 0 / not finite
// @retval CORE_ERR_EMPTY  n == 0
// @retval CORE_ERR_NAN    a coordinate is not finite (checked before anything is permuted)
// @retval CORE_ERR_CAPACITY n == UINT32_MAX (that index is BINS_NO_HINT)
core_err bins_build(bins *b, float *x, float *y, float *z, uint32_t n,
                    uint32_t *cell_start, uint32_t *cursor, uint32_t cells_max, float cell_size);

// Optional, after bins_build: fills safe[0, n) with each point's safe radius, half the distance to its
// nearest other point (quantised down to 1/255 of a cell; at most one cell, and on a flat grid
// (b->block) at most half a cell less rounding slack, the nearest other point being looked for only in
// the 3 x 3 columns around the point's own): within that radius of a point, no other point is nearer.
// Then a query whose hint (or first point found) lies that close to q returns at once: a warm-started
// query near the surface costs one distance. The table is indexed like the permuted points, must
// outlive b, and is dropped by the next bins_build. 1 byte per point (the scan then costs
// BINS_BYTES_PER_POINT + 1 = 15 bytes of static RAM per point).
// Cost: flat grid, cell by cell, one scan of the 3 x 3 columns' points (in 8-point windows) per point;
// otherwise one capped nearest-other-point query per point.
// @retval CORE_OK
// @retval CORE_ERR_ARG  NULL, or b not built
core_err bins_attach_safe(bins *b, uint8_t *safe);

// The one way to index a scan: bins_build over the cloud's points (permuted in place in c, the cell
// count chosen from the density, up to BINS_CELLS_MAX cells in s), then, when safe is not NULL,
// bins_attach_safe with safe (c->n bytes, e.g. a static uint8_t[CLOUD_POINTS_MAX]) so warm-started
// queries near the surface end at once. b keeps pointers into c, s and safe: they must outlive it.
// @retval CORE_OK
// @retval CORE_ERR_ARG, CORE_ERR_EMPTY, CORE_ERR_NAN, CORE_ERR_CAPACITY  as bins_build (b, c, s NULL: ARG)
core_err bins_build_cloud(bins *b, cloud *c, bins_storage *s, uint8_t *safe);

// Distance from q to its nearest point, exact to float rounding for any finite q, however far away.
// r_max caps the search: when no point lies within r_max the result is r_max (bounded cost,
// robust to outliers); pass a non-finite or huge r_max for the plain nearest neighbour.
// hint (may be NULL): in, a point index believed to be near q (BINS_NO_HINT for none), used as the
// first upper bound (the paper's reuse between nearby p); out, the index of the nearest point found
// (unchanged when the result is capped). A hint >= n (stale) is ignored; a far one only costs time.
// A NaN or infinite query coordinate returns NaN. b must have been built (CORE_ASSERT).
// Cost: with safe radii, a hint within its point's safe radius ends the query at once. Otherwise, on
// a flat grid (b->block: a 2.5D scan), the 2 x 2 columns nearest q are scanned as two fixed windows
// of 8 points (straight vectorisable loops, no data-dependent branch), and the query ends when the
// ball of the best distance lies inside them (q is at least half a cell inside their inner faces):
// near the surface that is nearly always. Else (and on any other grid) the general search: the
// query's own cell, then (its best point not safe) the cells meeting the ball of that distance; an
// empty own cell starts Chebyshev shells of cells around it, clipped to the ball of the best so far,
// stopping when the next shell is farther than that distance.
float bins_nearest(const bins *b, float qx, float qy, float qz, float r_max, uint32_t *hint);

// m queries at once: d[i] = bins_nearest(b, x[i], y[i], z[i], r_max, hints ? &hints[i] : NULL) for
// every i < m, bit for bit (NaN for a non-finite query point), in one loop that keeps the grid in
// registers. With hints and safe radii, the hint tests of a batch of queries run first, without a
// branch, and only the queries they leave open run the rest: a warm start costs no mispredicted
// branch. hints may be NULL; x, y, z, d must not be (CORE_ASSERT), nor b (as bins_nearest).
void bins_nearest_many(const bins *b, const float *x, const float *y, const float *z, uint32_t m, float r_max,
                       uint32_t *hints, float *d);

// Brute-force nearest distance over the same points, the oracle for tests and benchmarks; rounds the
// squared distance exactly as bins_nearest does, so the two are bit-equal on the same host.
float bins_nearest_brute(const bins *b, float qx, float qy, float qz);

#endif
