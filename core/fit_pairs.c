// Neighbour pairs by in-plane position (see fit_pairs.h).
#include "bins.h"      // bins_axis_index
#include "fit_pairs.h" // fit_pair_partner, FIT_PAIR_LAYERS_MAX, FIT_PAIR_COLUMNS_MAX
#include "fmath.h"     // fm_sqrtf

// First position in list[0..n) (ascending) whose index is >= key: bisection, <= 33 steps for 32 bits.
static uint32_t lower_bound(const uint32_t *list, uint32_t n, uint32_t key) {
    uint32_t lo = 0u, hi = n;
    while (lo < hi) {
        uint32_t mid = lo + (hi - lo) / 2u;
        if (list[mid] < key) lo = mid + 1u;
        else hi = mid;
    }
    return lo;
}

// How many cells of edge `cell` cover `dist`, at most `max`.
static uint32_t reach_cells(float dist, float cell, uint32_t max) {
    if (!(cell > 0.0f) || !(dist < (float)max * cell)) return max;
    uint32_t k = (uint32_t)(dist / cell) + 1u;
    return k < max ? k : max;
}

// The squared distance of scan points i and q in the plane normal to `normal`.
static float plane_dist2(const bins *b, uint32_t i, uint32_t q, const float normal[3]) {
    float dx = b->x[q] - b->x[i], dy = b->y[q] - b->y[i], dz = b->z[q] - b->z[i];
    float along = dx * normal[0] + dy * normal[1] + dz * normal[2];
    return dx * dx + dy * dy + dz * dz - along * along;
}

uint32_t fit_pair_partner(const bins *b, const uint32_t *list, uint32_t n, uint32_t stride, uint32_t pos,
                          const float normal[3], float near2, float reach_z) {
    uint32_t i = list[pos], best = UINT32_MAX;
    if (stride == 0u) stride = 1u;
    if (b->nz == 1u) { // one layer: the list's order within a cell is the scan's, which no height selects
        uint32_t q = pos + stride;
        return q < n && q > pos && plane_dist2(b, i, list[q], normal) <= near2 ? q : UINT32_MAX;
    }
    float px = b->x[i], py = b->y[i], pz = b->z[i], best2 = near2, near = fm_sqrtf(near2);
    uint32_t c[3], r[3];
    c[0] = bins_axis_index((px - b->lo[0]) * b->inv_cell[0], b->nx);
    c[1] = bins_axis_index((py - b->lo[1]) * b->inv_cell[1], b->ny);
    c[2] = bins_axis_index((pz - b->lo[2]) * b->inv_cell[2], b->nz);
    r[0] = reach_cells(near, b->cell[0], FIT_PAIR_COLUMNS_MAX);
    r[1] = reach_cells(near, b->cell[1], FIT_PAIR_COLUMNS_MAX);
    r[2] = reach_cells(reach_z + near, b->cell[2], FIT_PAIR_LAYERS_MAX);
    uint32_t x0 = c[0] > r[0] ? c[0] - r[0] : 0u, x1 = c[0] + r[0] < b->nx ? c[0] + r[0] : b->nx - 1u;
    uint32_t y0 = c[1] > r[1] ? c[1] - r[1] : 0u, y1 = c[1] + r[1] < b->ny ? c[1] + r[1] : b->ny - 1u;
    uint32_t z0 = c[2] > r[2] ? c[2] - r[2] : 0u, z1 = c[2] + r[2] < b->nz ? c[2] + r[2] : b->nz - 1u;
    for (uint32_t iz = z0; iz <= z1; iz++) {     // <= 2 FIT_PAIR_LAYERS_MAX + 1 layers
        for (uint32_t iy = y0; iy <= y1; iy++) { // <= 2 FIT_PAIR_COLUMNS_MAX + 1 rows
            uint32_t row = (iz * b->ny + iy) * b->nx; // a row's cells x0..x1: one run of indices
            uint32_t lo = lower_bound(list, n, b->cell_start[row + x0]);
            uint32_t hi = lower_bound(list, n, b->cell_start[row + x1 + 1u]);
            for (uint32_t p = lo + (stride - lo % stride) % stride; p < hi; p += stride) {
                if (p == pos) continue;
                float d2 = plane_dist2(b, i, list[p], normal);
                if (d2 < best2) best2 = d2, best = p;
            }
        }
    }
    return best;
}
