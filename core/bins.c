// Static bins: cell size from the point density, an in-place counting sort into cell order, and an
// exact nearest-neighbour query. On a flat (2.5D) grid it first scans the 2 x 2 columns nearest the
// query as fixed windows and stops when the best distance's ball lies inside them; otherwise it
// visits the cells meeting that ball, or Chebyshev shells around the query's cell, clipped to the
// ball of the best distance so far, and stops as soon as no unvisited cell can hold anything closer.
#include "bins.h"  // bins, bins_build, bins_nearest
#include "check.h" // CORE_ASSERT
#include "fmath.h" // fm_isfinite, fm_sqrtf

#include <stdbool.h> // bool

// A surface scan counts as flat (2.5D: cells sized for its area) while its smallest extent is under
// this many area-sized cells. A real volume cloud is thicker and gets cells sized for its volume.
#define BINS_FLAT_RATIO 8.0f
// Growth factor and step bound when the chosen cell gives too many cells: the cell is floored at
// 1e-6 of the extent, and 1.05^400 > 1e8 >> 1e6, so the loop always ends with a grid that fits.
#define BINS_GROW 1.05f
#define BINS_GROW_STEPS_MAX 400u
// Bisection steps for the cube root of the volume rule (interval shrinks 2^-40).
#define BINS_CBRT_STEPS 40u
// Keeps the rare general search out of bins_nearest's block path (GCC, Clang would inline the single
// call and spill the block path's registers); other compilers only lose that layout.
// BINS_INLINE puts the whole query into bins_nearest_many's loop (the grid's fields stay in registers).
#if defined(__GNUC__)
#define BINS_OUT_OF_LINE __attribute__((noinline, cold))
#define BINS_INLINE inline __attribute__((always_inline))
#else
#define BINS_OUT_OF_LINE
#define BINS_INLINE inline
#endif
// +infinity without <math.h>.
#define BINS_INF __builtin_inff()
// Relative rounding slack: cell boxes are treated as this much larger (times the coordinate
// magnitude) so that float rounding in cell assignment can never prune a cell holding the nearest point.
#define BINS_SLACK_REL 9.5367431640625e-7f // 2^-20
// On a flat grid a query scans a fixed window of BINS_WINDOW points per run of its 2 x 2 block (two
// cells along x, about 2 BINS_POINTS_PER_CELL points; a longer run adds a tail loop). A trip count
// known at compile time keeps the loop exits predicted and lets the compiler vectorise the distances.
#define BINS_WINDOW 8u
// Marks a best point that lies in the windows, its index not looked up yet (never a point index:
// n <= UINT32_MAX - 1, so indices stop at UINT32_MAX - 2).
#define BINS_IN_WINDOW (UINT32_MAX - 1u)
// Queries bins_nearest_many triages at a time (two stack arrays of this many entries).
#define BINS_BATCH 32u

// Squared distance, written once so bins_nearest and bins_nearest_brute round identically.
static inline float bins_d2(const bins *b, uint32_t i, float qx, float qy, float qz) {
    float dx = b->x[i] - qx, dy = b->y[i] - qy, dz = b->z[i] - qz;
    return dx * dx + dy * dy + dz * dz;
}

static inline uint32_t bins_cell_of(const bins *b, float x, float y, float z) {
    uint32_t ix = bins_axis_index((x - b->lo[0]) * b->inv_cell[0], b->nx);
    uint32_t iy = bins_axis_index((y - b->lo[1]) * b->inv_cell[1], b->ny);
    uint32_t iz = bins_axis_index((z - b->lo[2]) * b->inv_cell[2], b->nz);
    return (iz * b->ny + iy) * b->nx + ix;
}

// Cells along an axis of extent e for cell size c (at least 1), saturating instead of overflowing.
static uint32_t bins_axis_cells(float e, float c) {
    float k = e / c;
    if (!(k < 1.0e9f)) return 1000000000u;
    return (uint32_t)k + 1u;
}

// Cube root of v in [lo, hi] by bisection (no libm in the core).
static float bins_cbrt_in(float v, float lo, float hi) {
    for (uint32_t s = 0u; s < BINS_CBRT_STEPS; s++) {
        float mid = 0.5f * (lo + hi);
        if (mid * mid * mid < v)
            lo = mid;
        else
            hi = mid;
    }
    return 0.5f * (lo + hi);
}

// Cell edge that gives about BINS_POINTS_PER_CELL points per occupied cell: by length for a line,
// by area for a flat (2.5D) set, by volume otherwise. e holds the three extents. For a flat set,
// *flat is its thin axis, which then gets a single layer of cells (columns across the surface: a
// height-field scan puts only the points near the surface in each column, and the whole cell budget
// goes to the two long axes); otherwise *flat is 3.
static float bins_cell_from_density(const float e[3], uint32_t n, uint32_t *flat) {
    float e1 = e[0], e2 = e[1], e3 = e[2];
    uint32_t thin = (e[0] <= e[1] && e[0] <= e[2]) ? 0u : (e[1] <= e[2] ? 1u : 2u);
    *flat = 3u;
    // Sort descending: e1 >= e2 >= e3.
    if (e2 > e1) { float t = e1; e1 = e2; e2 = t; }
    if (e3 > e2) { float t = e2; e2 = e3; e3 = t; }
    if (e2 > e1) { float t = e1; e1 = e2; e2 = t; }
    if (!(e1 > 0.0f)) return 1.0f; // all points coincident: one cell of any size
    float cells = (float)n / BINS_POINTS_PER_CELL;
    if (cells <= 1.0f) return e1;
    float c1 = e1 / cells;
    if (c1 >= e2) return c1; // a line (or nearly)
    float c2 = fm_sqrtf(e1 / cells * e2);
    if (e3 < BINS_FLAT_RATIO * c2) { // flat: a surface scan
        *flat = thin;
        return c2;
    }
    // Volume: c^3 = e1 e2 e3 / cells, and c lies between c2 and e3 (c2 < e3 here).
    return bins_cbrt_in(c2 * c2 * e3, c2, e3);
}

// A few stray points (a missing return written as (0, 0, 0), a reflection 200 mm away) must not set
// the cells: sized for the box they stretch (and grown until that box fits in cells_max), the cells of
// the real surface each hold tens or hundreds of points and every query scans them all. The bulk along
// an axis leaves out 1 / BINS_TAIL_DIV of the points at each end (counted in a histogram of at most
// BINS_HIST_MAX bins over the box, in the cursor scratch). When it spans under half the box along some
// axis, the density rule takes the bulk's extents, and along each such axis the grid covers the bulk
// only: the points beyond it go to the outermost cells, which reach out to infinity (bins_gap). Every
// other axis, and every axis of a set without strays, keeps the box.
#define BINS_TAIL_DIV 100u
#define BINS_HIST_MAX 1024u
static void bins_bulk_range(const float *v, uint32_t n, float lo, float e, uint32_t *hist, uint32_t hn,
                            float *bulk_lo, float *bulk_e) {
    *bulk_lo = lo;
    *bulk_e = e;
    if (!(e > 0.0f) || hn < 4u) return;
    const float scale = (float)hn / e;
    for (uint32_t k = 0u; k < hn; k++) hist[k] = 0u;
    for (uint32_t i = 0u; i < n; i++) hist[bins_axis_index((v[i] - lo) * scale, hn)]++;
    const uint32_t tail = n / BINS_TAIL_DIV;
    uint32_t a = 0u, c = hist[0];
    while (c <= tail && a + 1u < hn) c += hist[++a]; // at most hn steps
    uint32_t z = hn - 1u;
    c = hist[z];
    while (c <= tail && z > a) c += hist[--z]; // at most hn steps
    *bulk_lo = lo + (float)a * (e / (float)hn);
    *bulk_e = (float)(z - a + 1u) * (e / (float)hn);
}

// The extents the density rule takes into rule (the bulk's when it spans under half the box along
// some axis, else the box's own e), and the grid's box into glo, ge: the bulk's along the axes the
// strays stretch, the box (lo, e) along the others.
static void bins_grid_box(const float *x, const float *y, const float *z, uint32_t n, const float lo[3],
                          const float e[3], uint32_t *hist, uint32_t cells_max, float rule[3], float glo[3],
                          float ge[3]) {
    const float *const v[3] = {x, y, z};
    const uint32_t hn = cells_max < BINS_HIST_MAX ? cells_max : BINS_HIST_MAX;
    bool strays = false;
    for (uint32_t k = 0u; k < 3u; k++) {
        bins_bulk_range(v[k], n, lo[k], e[k], hist, hn, &glo[k], &rule[k]);
        ge[k] = rule[k];
        if (!(rule[k] < 0.5f * e[k])) glo[k] = lo[k], ge[k] = e[k];
        else strays = true;
    }
    if (!strays)
        for (uint32_t k = 0u; k < 3u; k++) rule[k] = e[k];
}

core_err bins_build(bins *b, float *x, float *y, float *z, uint32_t n,
                    uint32_t *cell_start, uint32_t *cursor, uint32_t cells_max, float cell_size) {
    if (!b || !x || !y || !z || !cell_start || !cursor || cells_max == 0u) return CORE_ERR_ARG;
    if (!fm_isfinite(cell_size) || cell_size < 0.0f) return CORE_ERR_ARG;
    if (n == 0u) return CORE_ERR_EMPTY;
    if (n == BINS_NO_HINT) return CORE_ERR_CAPACITY; // the index value is reserved
    float lo[3] = {x[0], y[0], z[0]}, hi[3] = {x[0], y[0], z[0]};
    for (uint32_t i = 0u; i < n; i++) {
        if (!fm_isfinite(x[i]) || !fm_isfinite(y[i]) || !fm_isfinite(z[i])) return CORE_ERR_NAN;
        lo[0] = fm_minf(lo[0], x[i]);
        hi[0] = fm_maxf(hi[0], x[i]);
        lo[1] = fm_minf(lo[1], y[i]);
        hi[1] = fm_maxf(hi[1], y[i]);
        lo[2] = fm_minf(lo[2], z[i]);
        hi[2] = fm_maxf(hi[2], z[i]);
    }
    float e[3], mag = 0.0f;
    for (uint32_t k = 0u; k < 3u; k++) {
        e[k] = hi[k] - lo[k];
        if (!fm_isfinite(e[k])) return CORE_ERR_NAN; // extent beyond float range
        mag = fm_maxf(mag, fm_maxf(fm_absf(lo[k]), fm_absf(hi[k])));
    }
    float emax = fm_maxf(e[0], fm_maxf(e[1], e[2]));
    uint32_t flat = 3u;
    float rule[3];
    // From here on lo and e are the grid's box: the bulk's along axes that strays stretch.
    if (cell_size == 0.0f) {
        float glo[3], ge[3];
        bins_grid_box(x, y, z, n, lo, e, cursor, cells_max, rule, glo, ge);
        for (uint32_t k = 0u; k < 3u; k++) lo[k] = glo[k], e[k] = ge[k];
    }
    float cell = cell_size > 0.0f ? cell_size : bins_cell_from_density(rule, n, &flat);
    // A cell far below the coordinates' resolution would make indices meaningless.
    cell = fm_maxf(cell, fm_maxf(emax, mag) * 1.0e-6f);
    if (!(cell > 1.0e-30f)) cell = 1.0f;
    float ck[3];
    uint32_t nk[3] = {1u, 1u, 1u};
    bool fits = false;
    for (uint32_t s = 0u; s < BINS_GROW_STEPS_MAX && !fits; s++) {
        for (uint32_t k = 0u; k < 3u; k++) {
            ck[k] = k == flat ? e[k] + cell : cell; // the thin axis of a flat set: one layer
            nk[k] = bins_axis_cells(e[k], ck[k]);
        }
        uint64_t total = (uint64_t)nk[0] * nk[1] * nk[2];
        fits = total <= cells_max && nk[0] <= BINS_AXIS_MAX && nk[1] <= BINS_AXIS_MAX && nk[2] <= BINS_AXIS_MAX;
        if (!fits) cell *= BINS_GROW;
    }
    const uint32_t nx = nk[0], ny = nk[1], nz = nk[2];
    if (!fits) return CORE_ERR_CAPACITY; // unreachable for finite extents; kept as a guard
    b->x = x;
    b->y = y;
    b->z = z;
    b->n = n;
    b->cell_start = cell_start;
    b->cursor = cursor;
    b->cells_max = cells_max;
    b->nx = nx;
    b->ny = ny;
    b->nz = nz;
    for (uint32_t k = 0u; k < 3u; k++) b->lo[k] = lo[k];
    for (uint32_t k = 0u; k < 3u; k++) {
        b->cell[k] = ck[k];
        b->inv_cell[k] = 1.0f / ck[k];
    }
    b->slack = (mag + emax) * BINS_SLACK_REL;
    b->safe = 0;
    b->safe_unit = 0.0f;
    uint32_t cells = nx * ny * nz;

    // Counting sort, American-flag style: count, prefix sums, then swap each point straight into
    // its cell's next free slot. Every swap settles one point for good, so at most 2n steps.
    for (uint32_t c = 0u; c < cells; c++) cursor[c] = 0u;
    for (uint32_t i = 0u; i < n; i++) cursor[bins_cell_of(b, x[i], y[i], z[i])]++;
    cell_start[0] = 0u;
    for (uint32_t c = 0u; c < cells; c++) {
        cell_start[c + 1u] = cell_start[c] + cursor[c];
        cursor[c] = cell_start[c];
    }
    uint64_t steps = 0u;
    const uint64_t steps_max = 2u * (uint64_t)n + cells;
    for (uint32_t c = 0u; c < cells; c++) {
        while (cursor[c] < cell_start[c + 1u]) {
            CORE_ASSERT(++steps <= steps_max);
            uint32_t i = cursor[c];
            uint32_t d = bins_cell_of(b, x[i], y[i], z[i]);
            if (d == c) {
                cursor[c]++;
                continue;
            }
            uint32_t j = cursor[d]++;
            float t;
            t = x[i]; x[i] = x[j]; x[j] = t;
            t = y[i]; y[i] = y[j]; y[j] = t;
            t = z[i]; z[i] = z[j]; z[j] = t;
        }
    }
    b->block = nz == 1u && nx >= 2u && ny >= 2u && n >= BINS_WINDOW ? 1u : 0u;
    return CORE_OK;
}

// Distance from coordinate q to cell i of n along an axis, the slab [a, a + w] widened by s on both
// sides (0 inside). The first and last cells reach out to infinity: they hold the points beyond the
// grid's box (strays; bins_grid_box).
static inline float bins_gap(float q, float a, float w, float s, uint32_t i, uint32_t n) {
    float below = i > 0u ? (a - s) - q : 0.0f, above = i + 1u < n ? q - (a + w + s) : 0.0f;
    return below > 0.0f ? below : (above > 0.0f ? above : 0.0f);
}

// The k-th index of [lo, hi] in order of distance from c (c, c-1, c+1, ...; then the longer side):
// rows nearest the query first, so the best distance shrinks early and prunes more.
static inline int32_t bins_order(int32_t c, int32_t lo, int32_t hi, int32_t k) {
    if (c <= lo) return lo + k;
    if (c >= hi) return hi - k;
    int32_t below = c - lo, above = hi - c, m = below < above ? below : above;
    if (k <= 2 * m) {
        int32_t h = (k + 1) >> 1;
        return (k & 1) ? c - h : c + h;
    }
    return below > above ? c - (k - m) : c + (k - m);
}

// Scans points [i0, i1) for anything closer than *best2.
static inline void bins_scan(const bins *b, uint32_t i0, uint32_t i1, float qx, float qy, float qz,
                             float *best2, uint32_t *bi) {
    const float *X = b->x, *Y = b->y, *Z = b->z;
    float bb = *best2;
    uint32_t bj = *bi;
    for (uint32_t i = i0; i < i1; i++) {
        float dx = X[i] - qx, dy = Y[i] - qy, dz = Z[i] - qz;
        float d2 = dx * dx + dy * dy + dz * dz;
        // Without branches (cmov, minss): which point wins is data-dependent and mispredicts otherwise.
        const bool closer = d2 < bb;
        bj = closer ? i : bj;
        bb = closer ? d2 : bb;
    }
    *best2 = bb;
    *bi = bj;
}

// The squared distances of one query to its two windows, and the pairwise minima that reduce them:
// e[k] = min(d[k], d[k + 8]), f[k] = min(e[k], e[k + 4]); kept so the winner is found in three steps.
typedef struct bins_win {
    float d[2u * BINS_WINDOW];
    float e[BINS_WINDOW];
    float f[BINS_WINDOW / 2u];
} bins_win;

// Squared distances from q to the windows [a, a + BINS_WINDOW) and [c, c + BINS_WINDOW) into w,
// and their minimum. Straight loops of a fixed length over contiguous coordinates: the compiler
// vectorises them (4 floats per instruction on SSE2), no branches.
static inline float bins_windows(const bins *b, uint32_t a, uint32_t c, float qx, float qy, float qz, bins_win *w) {
    const float *xa = b->x + a, *ya = b->y + a, *za = b->z + a;
    const float *xc = b->x + c, *yc = b->y + c, *zc = b->z + c;
    for (uint32_t k = 0u; k < BINS_WINDOW; k++) {
        const float dx = xa[k] - qx, dy = ya[k] - qy, dz = za[k] - qz;
        w->d[k] = dx * dx + dy * dy + dz * dz;
    }
    for (uint32_t k = 0u; k < BINS_WINDOW; k++) {
        const float dx = xc[k] - qx, dy = yc[k] - qy, dz = zc[k] - qz;
        w->d[BINS_WINDOW + k] = dx * dx + dy * dy + dz * dz;
    }
    for (uint32_t k = 0u; k < BINS_WINDOW; k++)
        w->e[k] = w->d[BINS_WINDOW + k] < w->d[k] ? w->d[BINS_WINDOW + k] : w->d[k];
    for (uint32_t k = 0u; k < BINS_WINDOW / 2u; k++)
        w->f[k] = w->e[BINS_WINDOW / 2u + k] < w->e[k] ? w->e[BINS_WINDOW / 2u + k] : w->e[k];
    return fm_minf(fm_minf(w->f[0], w->f[1]), fm_minf(w->f[2], w->f[3]));
}

// Index of a window point at squared distance m (m came from w: some f, e and d equal it), back
// down the reduction: the f lane, then which half of e, then which window of d.
static inline uint32_t bins_window_index(const bins_win *w, float m, uint32_t a, uint32_t c) {
    // Selects written to become conditional moves: which lane wins is data, not a pattern to predict.
    uint32_t k = 3u;
    k = w->f[2] == m ? 2u : k;
    k = w->f[1] == m ? 1u : k;
    k = w->f[0] == m ? 0u : k;
    k += w->e[k] == m ? 0u : BINS_WINDOW / 2u;
    return (w->d[k] == m ? a : c) + k;
}

_Static_assert(BINS_WINDOW == 8u, "bins_windows' last reduction step is written for 8-point windows");

// Squared safe radius of point i: no other point is nearer to anything within it.
static inline float bins_safe_r2(const bins *b, uint32_t i) {
    const float r = (float)b->safe[i] * b->safe_unit;
    return r * r;
}

// What one query carries through its helpers.
typedef struct bins_q {
    float qx, qy, qz;    // the query
    float gx, gy, gz;    // the query in grid units
    int32_t cx, cy, cz;  // its cell, clamped to the grid
    float qs;            // rounding slack for this query
    float best2;         // squared distance of the best point so far (or of the cap)
    uint32_t bi;         // that point, or BINS_NO_HINT
} bins_q;

static inline void bins_scan_cell(const bins *b, bins_q *s, uint32_t c) {
    bins_scan(b, b->cell_start[c], b->cell_start[c + 1u], s->qx, s->qy, s->qz, &s->best2, &s->bi);
}

// Once some point is known, every closer point lies in the ball of radius sqrt(best2) and so in the
// cells its bounding box meets: visit those (rows of contiguous cells), skipping the cells already
// scanned: columns [sx0, sx1] of rows [sy0, sy1] in layer sz (the own cell, or a flat grid's 2 x 2 block).
static void bins_sweep_ball(const bins *b, bins_q *s, uint32_t sx0, uint32_t sx1, uint32_t sy0, uint32_t sy1,
                            uint32_t sz) {
    const float rad = fm_sqrtf(s->best2) + s->qs;
    const float rx = rad * b->inv_cell[0], ry = rad * b->inv_cell[1], rz = rad * b->inv_cell[2];
    const uint32_t x0 = bins_axis_index(s->gx - rx, b->nx), x1 = bins_axis_index(s->gx + rx, b->nx);
    const uint32_t y0 = bins_axis_index(s->gy - ry, b->ny), y1 = bins_axis_index(s->gy + ry, b->ny);
    const uint32_t z0 = bins_axis_index(s->gz - rz, b->nz), z1 = bins_axis_index(s->gz + rz, b->nz);
    const uint32_t *cs = b->cell_start;
    for (uint32_t iz = z0; iz <= z1; iz++) {
        const float gzb = bins_gap(s->qz, b->lo[2] + (float)iz * b->cell[2], b->cell[2], s->qs, iz, b->nz);
        const float dz2 = gzb * gzb;
        if (dz2 >= s->best2) continue;
        for (uint32_t iy = y0; iy <= y1; iy++) {
            const float gyb = bins_gap(s->qy, b->lo[1] + (float)iy * b->cell[1], b->cell[1], s->qs, iy, b->ny);
            if (dz2 + gyb * gyb >= s->best2) continue;
            const uint32_t row = (iz * b->ny + iy) * b->nx;
            uint32_t a = row + x0, e = row + x1;
            if (iz == sz && iy >= sy0 && iy <= sy1 && sx0 <= x1 && sx1 >= x0) {
                // split the run around the cells already scanned
                if (sx0 > x0) bins_scan(b, cs[a], cs[row + sx0], s->qx, s->qy, s->qz, &s->best2, &s->bi);
                if (sx1 >= x1) continue;
                a = row + sx1 + 1u;
            }
            bins_scan(b, cs[a], cs[e + 1u], s->qx, s->qy, s->qz, &s->best2, &s->bi);
        }
    }
}

// The general search when nothing is known yet: Chebyshev shells r = r_first, r_first + 1, ...
// around the query's cell, clipped to the ball of the best distance so far, until the next shell is
// farther than that distance or no cells remain.
static void bins_shells(const bins *b, bins_q *s, int32_t r_first) {
    const float cwx = b->cell[0], cwy = b->cell[1], cwz = b->cell[2];
    const float lx = b->lo[0], ly = b->lo[1], lz = b->lo[2];
    const float qx = s->qx, qy = s->qy, qz = s->qz, gx = s->gx, gy = s->gy, gz = s->gz, qs = s->qs;
    const int32_t nx = (int32_t)b->nx, ny = (int32_t)b->ny, nz = (int32_t)b->nz;
    const int32_t cx = s->cx, cy = s->cy, cz = s->cz;
    const uint32_t *cs = b->cell_start;
    float best2 = s->best2;
    uint32_t bi = s->bi;
    int32_t r_last = nx;
    if (ny > r_last) r_last = ny;
    if (nz > r_last) r_last = nz;

    for (int32_t r = r_first; r < r_last; r++) {
        // Shell r clipped to the cells meeting the ball of radius sqrt(best2) (+ slack).
        int32_t x0 = cx - r, x1 = cx + r, y0 = cy - r, y1 = cy + r, z0 = cz - r, z1 = cz + r;
        int32_t a;
        if (best2 < BINS_INF) {
            const float rad = fm_sqrtf(best2) + qs;
            const float rx = rad * b->inv_cell[0], ry = rad * b->inv_cell[1], rz = rad * b->inv_cell[2];
            a = (int32_t)bins_axis_index(gx - rx, b->nx); if (a > x0) x0 = a;
            a = (int32_t)bins_axis_index(gx + rx, b->nx); if (a < x1) x1 = a;
            a = (int32_t)bins_axis_index(gy - ry, b->ny); if (a > y0) y0 = a;
            a = (int32_t)bins_axis_index(gy + ry, b->ny); if (a < y1) y1 = a;
            a = (int32_t)bins_axis_index(gz - rz, b->nz); if (a > z0) z0 = a;
            a = (int32_t)bins_axis_index(gz + rz, b->nz); if (a < z1) z1 = a;
        } else {
            if (x0 < 0) x0 = 0;
            if (x1 > nx - 1) x1 = nx - 1;
            if (y0 < 0) y0 = 0;
            if (y1 > ny - 1) y1 = ny - 1;
            if (z0 < 0) z0 = 0;
            if (z1 > nz - 1) z1 = nz - 1;
        }
        // Rows off the shell's y and z faces add only their end cells; when both ends are clipped
        // away only the face rows remain, so the y loop shrinks to two rows.
        const bool x_ends = (cx - r >= x0) || (cx + r <= x1);
        for (int32_t kz = 0; kz <= z1 - z0; kz++) {
            const int32_t iz = bins_order(cz, z0, z1, kz);
            const float gzb = bins_gap(qz, lz + (float)iz * cwz, cwz, qs, (uint32_t)iz, b->nz);
            const float dz2 = gzb * gzb;
            if (dz2 >= best2) continue;
            const bool zface = iz == cz - r || iz == cz + r;
            const int32_t ky_last = (zface || x_ends) ? y1 - y0 : (y0 <= y1 ? 1 : -1);
            for (int32_t ky = 0; ky <= ky_last; ky++) {
                int32_t iy;
                if (zface || x_ends) {
                    iy = bins_order(cy, y0, y1, ky);
                } else {
                    iy = ky == 0 ? cy - r : cy + r;
                    if (iy < y0 || iy > y1) continue;
                }
                const float gyb = bins_gap(qy, ly + (float)iy * cwy, cwy, qs, (uint32_t)iy, b->ny);
                const float dyz2 = dz2 + gyb * gyb;
                if (dyz2 >= best2) continue;
                const uint32_t row = ((uint32_t)iz * (uint32_t)ny + (uint32_t)iy) * (uint32_t)nx;
                if (zface || iy == cy - r || iy == cy + r) {
                    // On a face: the whole clipped row is in the shell, one contiguous run of points.
                    if (x0 <= x1) bins_scan(b, cs[row + (uint32_t)x0], cs[row + (uint32_t)x1 + 1u], qx, qy, qz, &best2, &bi);
                    continue;
                }
                if (cx - r >= x0) {
                    const float gxb = bins_gap(qx, lx + (float)(cx - r) * cwx, cwx, qs, (uint32_t)(cx - r), b->nx);
                    if (dyz2 + gxb * gxb < best2) {
                        const uint32_t c = row + (uint32_t)(cx - r);
                        bins_scan(b, cs[c], cs[c + 1u], qx, qy, qz, &best2, &bi);
                    }
                }
                if (cx + r <= x1) {
                    const float gxb = bins_gap(qx, lx + (float)(cx + r) * cwx, cwx, qs, (uint32_t)(cx + r), b->nx);
                    if (dyz2 + gxb * gxb < best2) {
                        const uint32_t c = row + (uint32_t)(cx + r);
                        bins_scan(b, cs[c], cs[c + 1u], qx, qy, qz, &best2, &bi);
                    }
                }
            }
        }
        // Lower bound on the distance to any cell of shell r + 1: the nearest of the six slab
        // faces that still have cells beyond them. None left: every cell has been considered.
        float lb = BINS_INF;
        bool more = false;
        if (cx + r + 1 < nx) { more = true; lb = fm_minf(lb, lx + (float)(cx + r + 1) * cwx - qx); }
        if (cx - r - 1 >= 0) { more = true; lb = fm_minf(lb, qx - (lx + (float)(cx - r) * cwx)); }
        if (cy + r + 1 < ny) { more = true; lb = fm_minf(lb, ly + (float)(cy + r + 1) * cwy - qy); }
        if (cy - r - 1 >= 0) { more = true; lb = fm_minf(lb, qy - (ly + (float)(cy - r) * cwy)); }
        if (cz + r + 1 < nz) { more = true; lb = fm_minf(lb, lz + (float)(cz + r + 1) * cwz - qz); }
        if (cz - r - 1 >= 0) { more = true; lb = fm_minf(lb, qz - (lz + (float)(cz - r) * cwz)); }
        if (!more) break;
        lb -= qs;
        if (lb > 0.0f && lb * lb >= best2) break;
    }
    s->best2 = best2;
    s->bi = bi;
}

// |v| in two instructions (max(v, -v)); NaN never reaches it.
static inline float bins_abs(float v) { return fm_maxf(v, -v); }

// The general search, from the best point so far in s (if any): the query's own cell (unless the
// flat grid's block path has scanned its 2 x 2 columns from (fx, fy) already: fx >= 0), then (its best
// point not safe) the cells meeting the ball of the best distance, or Chebyshev shells when nothing
// is known yet.
BINS_OUT_OF_LINE static void bins_search(const bins *b, bins_q *s, int32_t fx, int32_t fy) {
    s->cx = (int32_t)bins_axis_index(s->gx, b->nx);
    s->cy = (int32_t)bins_axis_index(s->gy, b->ny);
    s->cz = (int32_t)bins_axis_index(s->gz, b->nz);
    uint32_t sx0 = (uint32_t)s->cx, sx1 = sx0, sy0 = (uint32_t)s->cy, sy1 = sy0;
    if (fx >= 0) {
        sx0 = (uint32_t)fx, sx1 = sx0 + 1u, sy0 = (uint32_t)fy, sy1 = sy0 + 1u; // holds the own cell
    } else {
        // The query's own cell first: usually it holds the nearest point or one close to it.
        const uint32_t own = ((uint32_t)s->cz * b->ny + (uint32_t)s->cy) * b->nx + (uint32_t)s->cx;
        bins_scan_cell(b, s, own);
    }
    if (s->best2 < BINS_INF) {
        if (!(b->safe && s->bi != BINS_NO_HINT && s->best2 <= bins_safe_r2(b, s->bi)))
            bins_sweep_ball(b, s, sx0, sx1, sy0, sy1, (uint32_t)s->cz);
    } else {
        bins_shells(b, s, 1);
    }
}

static BINS_INLINE float bins_query(const bins *b, float qx, float qy, float qz, float r_max, uint32_t *hint) {
    CORE_ASSERT(b != 0 && b->n > 0u && b->cell_start != 0);
    const float nonfinite = (qx - qx) + (qy - qy) + (qz - qz); // 0, or NaN if any coordinate is not finite
    if (nonfinite != 0.0f) return nonfinite;
    const bool capped = fm_isfinite(r_max) && r_max >= 0.0f;
    // Locals, not a bins_q: its address goes to the rare general search only, built on the way there.
    float best2 = capped ? r_max * r_max : BINS_INF;
    uint32_t bi = BINS_NO_HINT;
    if (hint && *hint < b->n) {
        const float d2 = bins_d2(b, *hint, qx, qy, qz);
        if (d2 < best2) {
            best2 = d2;
            bi = *hint;
        }
    }
    // A hint whose safe ball holds q is the nearest point: the warm-started query ends here.
    if (b->safe && bi != BINS_NO_HINT && best2 <= bins_safe_r2(b, bi)) return fm_sqrtf(best2);
    const float gx = (qx - b->lo[0]) * b->inv_cell[0], gy = (qy - b->lo[1]) * b->inv_cell[1];
    // Rounding slack for this query: the grid's own plus a share of the query's magnitude.
    const float qs = b->slack + (bins_abs(qx) + bins_abs(qy) + bins_abs(qz)) * BINS_SLACK_REL;
    bool done = false;
    int32_t block_x = -1, block_y = -1; // the 2 x 2 block scanned, if any (bins_search skips it)
    if (b->block) {
        // A flat grid: the 2 x 2 columns nearest q (its own and the neighbours across its nearer
        // faces), two runs of contiguous points scanned as fixed windows. Done when the ball of the
        // best distance lies inside the block (q is at least half a cell inside each inner face).
        const int32_t nx = (int32_t)b->nx, ny = (int32_t)b->ny;
        const float tx = fm_minf(fm_maxf(gx - 0.5f, 0.0f), (float)(nx - 2));
        const float ty = fm_minf(fm_maxf(gy - 0.5f, 0.0f), (float)(ny - 2));
        const int32_t fx = (int32_t)tx, fy = (int32_t)ty;
        block_x = fx, block_y = fy;
        const uint32_t c0 = (uint32_t)fy * b->nx + (uint32_t)fx, c1 = c0 + b->nx, last = b->n - BINS_WINDOW;
        const uint32_t *cs = b->cell_start;
        const uint32_t a0 = cs[c0], e0 = cs[c0 + 2u], a1 = cs[c1], e1 = cs[c1 + 2u];
        const uint32_t w0 = a0 < last ? a0 : last, w1 = a1 < last ? a1 : last;
        bins_win win;
        const float m = bins_windows(b, w0, w1, qx, qy, qz, &win);
        const bool nearer = m < best2;
        bi = nearer ? BINS_IN_WINDOW : bi;
        best2 = nearer ? m : best2;
        if (e0 > w0 + BINS_WINDOW) bins_scan(b, w0 + BINS_WINDOW, e0, qx, qy, qz, &best2, &bi);
        if (e1 > w1 + BINS_WINDOW) bins_scan(b, w1 + BINS_WINDOW, e1, qx, qy, qz, &best2, &bi);
        // Room to the block's faces in cells; a face on the grid's edge has nothing beyond it.
        const float fxf = (float)fx, fyf = (float)fy;
        const float rx = fm_minf(fx > 0 ? gx - fxf : BINS_INF, fx + 2 < nx ? fxf + 2.0f - gx : BINS_INF);
        const float ry = fm_minf(fy > 0 ? gy - fyf : BINS_INF, fy + 2 < ny ? fyf + 2.0f - gy : BINS_INF);
        const float room = fm_minf(rx * b->cell[0], ry * b->cell[1]) - qs;
        done = room > 0.0f && best2 <= room * room;
        if (bi == BINS_IN_WINDOW && (hint || !done)) bi = bins_window_index(&win, best2, w0, w1);
    }
    if (!done) {
        bins_q s;
        s.qx = qx, s.qy = qy, s.qz = qz;
        s.gx = gx, s.gy = gy, s.gz = (qz - b->lo[2]) * b->inv_cell[2];
        s.qs = qs;
        s.best2 = best2;
        s.bi = bi;
        bins_search(b, &s, block_x, block_y);
        best2 = s.best2;
        bi = s.bi;
    }
    if (bi == BINS_NO_HINT) return capped ? r_max : fm_sqrtf(best2);
    if (hint) *hint = bi;
    return fm_sqrtf(best2);
}

// Squared distance from q to the nearest of the BINS_WINDOW points from a (vectorised like bins_windows).
static inline float bins_window_min(const bins *b, uint32_t a, float qx, float qy, float qz) {
    const float *xa = b->x + a, *ya = b->y + a, *za = b->z + a;
    float d[BINS_WINDOW];
    for (uint32_t k = 0u; k < BINS_WINDOW; k++) {
        const float dx = xa[k] - qx, dy = ya[k] - qy, dz = za[k] - qz;
        d[k] = dx * dx + dy * dy + dz * dz;
    }
    float f[BINS_WINDOW / 2u];
    for (uint32_t k = 0u; k < BINS_WINDOW / 2u; k++)
        f[k] = d[BINS_WINDOW / 2u + k] < d[k] ? d[BINS_WINDOW / 2u + k] : d[k];
    return fm_minf(fm_minf(f[0], f[1]), fm_minf(f[2], f[3]));
}

// Safe radius in steps for a nearest-other distance d (quantised down, and shrunk by 2^-12 more,
// so a float comparison near the edge stays on the safe side).
static inline uint8_t bins_safe_steps(float d, float cell) {
    const float steps = 0.5f * d * (255.0f / cell * (1.0f - 2.44140625e-4f));
    const uint32_t q = steps >= 255.0f ? 255u : (steps > 0.0f ? (uint32_t)steps : 0u);
    return (uint8_t)q; // a ternary of two uint8_t is an int: -Wconversion at -O1 (make sanitize)
}

// Safe radii on a flat grid (b->block), cell by cell: each point's nearest other point among the
// 3 x 3 columns around its own (three runs of contiguous points, scanned in windows), capped at the
// distance every point outside them keeps: one cell, less the rounding slack on both points. A capped
// radius is smaller than the truth, never larger, and the cap only bites on points with no
// neighbour within a cell.
static void bins_safe_flat(bins *b, uint8_t *safe) {
    const uint32_t nx = b->nx, ny = b->ny, last = b->n - BINS_WINDOW, *cs = b->cell_start;
    const float cell = fm_minf(b->cell[0], b->cell[1]), cap = cell - 4.0f * b->slack;
    const float cap2 = cap > 0.0f ? cap * cap : 0.0f;
    for (uint32_t cy = 0u; cy < ny; cy++) {
        const uint32_t y0 = cy > 0u ? cy - 1u : 0u, y1 = cy + 1u < ny ? cy + 1u : ny - 1u;
        for (uint32_t cx = 0u; cx < nx; cx++) {
            const uint32_t c = cy * nx + cx;
            const uint32_t x0 = cx > 0u ? cx - 1u : 0u, x1 = cx + 1u < nx ? cx + 1u : nx - 1u;
            for (uint32_t i = cs[c]; i < cs[c + 1u]; i++) {
                // The nearest *other* point: hide point i at infinity while it is the query.
                const float qx = b->x[i], qy = b->y[i], qz = b->z[i];
                b->x[i] = BINS_INF;
                float best2 = cap2;
                for (uint32_t ry = y0; ry <= y1; ry++) {
                    const uint32_t a = cs[ry * nx + x0], e = cs[ry * nx + x1 + 1u];
                    for (uint32_t w = a; w < e; w += BINS_WINDOW)
                        best2 = fm_minf(best2, bins_window_min(b, w < last ? w : last, qx, qy, qz));
                }
                b->x[i] = qx;
                safe[i] = bins_safe_steps(fm_sqrtf(best2), cell);
            }
        }
    }
}

float bins_nearest(const bins *b, float qx, float qy, float qz, float r_max, uint32_t *hint) {
    return bins_query(b, qx, qy, qz, r_max, hint);
}

void bins_nearest_many(const bins *b, const float *x, const float *y, const float *z, uint32_t m, float r_max,
                       uint32_t *hints, float *d) {
    CORE_ASSERT(x != 0 && y != 0 && z != 0 && d != 0);
    if (hints && b->safe) {
        // Warm-started with safe radii: first every hint's test, branch-free, listing the queries it
        // does not settle; then only those, in full. Whether a hint settles its query is a coin toss
        // query by query: as a branch it would be mispredicted about every other time.
        const float cap2 = fm_isfinite(r_max) && r_max >= 0.0f ? r_max * r_max : BINS_INF;
        for (uint32_t i0 = 0u; i0 < m; i0 += BINS_BATCH) {
            const uint32_t i1 = m - i0 > BINS_BATCH ? i0 + BINS_BATCH : m;
            uint32_t todo[BINS_BATCH], k = 0u;
            for (uint32_t i = i0; i < i1; i++) {
                const uint32_t h = hints[i] < b->n ? hints[i] : 0u;
                const float d2 = bins_d2(b, h, x[i], y[i], z[i]);
                // Bitwise, not &&: no branch. ok is bins_query's own hint test.
                const uint32_t ok = (uint32_t)(hints[i] < b->n) & (uint32_t)(d2 <= bins_safe_r2(b, h)) &
                                    (uint32_t)(d2 < cap2);
                d[i] = fm_sqrtf(d2);
                todo[k] = i;
                k += 1u - ok;
            }
            for (uint32_t j = 0u; j < k; j++) {
                const uint32_t i = todo[j];
                d[i] = bins_query(b, x[i], y[i], z[i], r_max, &hints[i]);
            }
        }
    } else if (hints)
        for (uint32_t i = 0u; i < m; i++) d[i] = bins_query(b, x[i], y[i], z[i], r_max, &hints[i]);
    else
        for (uint32_t i = 0u; i < m; i++) d[i] = bins_query(b, x[i], y[i], z[i], r_max, 0);
}

core_err bins_attach_safe(bins *b, uint8_t *safe) {
    if (!b || !safe || !b->cell_start || b->n == 0u) return CORE_ERR_ARG;
    b->safe = 0; // the queries below must not use a half-filled table
    const float cell = fm_minf(b->cell[0], fm_minf(b->cell[1], b->cell[2]));
    if (b->block) {
        bins_safe_flat(b, safe);
    } else {
        uint32_t hint = BINS_NO_HINT;
        for (uint32_t i = 0u; i < b->n; i++) {
            // The nearest *other* point: hide point i at infinity for its own query (its cell range is
            // fixed, so the grid is unaffected), capped at two cells since radii stop at one.
            const float xi = b->x[i];
            b->x[i] = BINS_INF;
            const float d = bins_nearest(b, xi, b->y[i], b->z[i], 2.0f * cell, &hint);
            b->x[i] = xi;
            safe[i] = bins_safe_steps(d, cell);
            hint = i; // the next point in cell order is usually beside this one
        }
    }
    b->safe = safe;
    b->safe_unit = cell / 255.0f;
    return CORE_OK;
}

core_err bins_build_cloud(bins *b, cloud *c, bins_storage *s, uint8_t *safe) {
    if (!c || !s) return CORE_ERR_ARG;
    core_err e = bins_build(b, c->x, c->y, c->z, c->n, s->cell_start, s->cursor, BINS_CELLS_MAX, 0.0f);
    if (e == CORE_OK && safe) e = bins_attach_safe(b, safe);
    return e;
}

float bins_nearest_brute(const bins *b, float qx, float qy, float qz) {
    CORE_ASSERT(b != 0 && b->n > 0u);
    float best2 = BINS_INF;
    for (uint32_t i = 0u; i < b->n; i++) {
        float d2 = bins_d2(b, i, qx, qy, qz);
        if (d2 < best2) best2 = d2;
    }
    return fm_sqrtf(best2);
}
