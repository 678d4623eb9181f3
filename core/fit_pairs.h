// Neighbour pairs of a point list for the noise estimates (fit_cost.c's noise shape and the residuals'
// lag-1 correlation), in an order that does not depend on the points' heights.
#ifndef CORE_FIT_PAIRS_H
#define CORE_FIT_PAIRS_H

#include <stdint.h> // uint32_t

#include "bins.h" // bins

// The grid layers above and below a point's own that its partner is looked for in, at most. The
// partner of a point is its nearest in the plane, so its layer must not matter: with cubic cells of
// about BINS_POINTS_PER_CELL points, a pair's height difference is the noise's (a few cap widths) plus
// the slope over one spacing, which the reach (below) covers up to this many layers.
#define FIT_PAIR_LAYERS_MAX 4u
// The grid columns beside a point's own that its partner is looked for in, at most (a strided list's
// neighbour lies a few cells away).
#define FIT_PAIR_COLUMNS_MAX 3u

// Position (in list[0..n)) of the partner of list[pos]: on a grid of one layer (b->nz == 1) the list's
// next point at `stride`, pos + stride (the list's order within a cell is the scan's own, which no
// coordinate selects); on several layers, among the positions p with p % stride == 0, p != pos, the
// one nearest to it in the plane normal to `normal` (unit, scan frame). Either only if within
// sqrt(near2) of it in that plane; UINT32_MAX when none is. (The nearest is chosen by its in-plane
// position, which noise along an oblique ray moves too: a pair so chosen under-reads such noise a
// little, so it is kept to the grids where the list's order pairs by height.) list must be ascending (the bins' cell order: a cell's
// points are a contiguous run of indices); the search covers the cells within sqrt(near2) across and
// reach_z along z (both clamped to the *_MAX above), so a partner is chosen by its in-plane position
// alone, whatever grid layer its height fell into. Consecutive points of the list share a layer, and
// on a scan whose grid has several layers that pairs points of similar heights: their difference
// under-reads vertical noise (by 2.4x on a 5-layer grid under heavy noise).
uint32_t fit_pair_partner(const bins *b, const uint32_t *list, uint32_t n, uint32_t stride, uint32_t pos,
                          const float normal[3], float near2, float reach_z);

#endif
