// Goal: bins_nearest returns exactly the brute-force nearest distance for every kind of point set the
// scans produce or that breaks grids (random volumes, duplicates, points on cell borders, one point,
// all coincident, lines, planes, a thin 2.5D 0.5 mm grid) and for queries near and 1 m away; warm
// starts (good, bad, stale hints) and capped queries equal their definitions; bins_build rejects bad
// input and keeps every point exactly once; all of it again with safe radii attached (the shortcut),
// whose radii are checked against a double brute force; the flat grids' 2 x 2 block path at its
// edges (overflowing windows, shifted windows, queries on faces and far off the surface).
// Method: seeded point sets; every query compared bit-for-bit with bins_nearest_brute (same float
// formula) and, within float rounding, with an independent brute force in double written here.
#include <stdint.h>      // uint32_t
#include <stdlib.h>      // qsort
#include <string.h>      // memcpy
#include "tests/check.h" // RUN, CHECK, CHECK_NEAR
#include "core/bins.h"   // bins_build, bins_nearest, bins_nearest_brute

#define NMAX 40000u

static float px[NMAX], py[NMAX], pz[NMAX];
static float ox[NMAX], oy[NMAX], oz[NMAX]; // the points as given, before the permutation
static bins_storage store;
static uint8_t safe[NMAX];
static int with_safe; // the second run of every case attaches safe radii (bins_attach_safe)
static bins B;
static uint64_t rng_state;

static void rng_seed(uint64_t s) { rng_state = s * 0x9E3779B97F4A7C15ull + 1u; }
static double rng_unit(void) { // [0, 1)
    rng_state ^= rng_state << 13;
    rng_state ^= rng_state >> 7;
    rng_state ^= rng_state << 17;
    return (double)(rng_state >> 11) * (1.0 / 9007199254740992.0);
}
static float rng_range(double lo, double hi) { return (float)(lo + (hi - lo) * rng_unit()); }

// Independent oracle: nearest distance in double over the original (unpermuted) points.
static double brute_double(uint32_t n, float qx, float qy, float qz) {
    double best = INFINITY;
    for (uint32_t i = 0; i < n; i++) {
        double dx = (double)ox[i] - qx, dy = (double)oy[i] - qy, dz = (double)oz[i] - qz;
        double d = dx * dx + dy * dy + dz * dz;
        if (d < best) best = d;
    }
    return sqrt(best);
}

// Safe radii must be no more than half the distance from each point to its nearest other point, and
// (to be of use) no less than that, up to two quantisation steps, wherever that distance is under a cell.
static int check_safe_radii(uint32_t n) {
    int bad = 0, loose = 0;
    const double cell = 255.0 * B.safe_unit;
    for (uint32_t i = 0; i < n && B.safe; i++) {
        double best = INFINITY;
        for (uint32_t j = 0; j < n; j++) {
            if (j == i) continue;
            double dx = (double)B.x[j] - B.x[i], dy = (double)B.y[j] - B.y[i], dz = (double)B.z[j] - B.z[i];
            double d = sqrt(dx * dx + dy * dy + dz * dz);
            if (d < best) best = d;
        }
        if ((double)B.safe[i] * B.safe_unit > 0.5 * best) bad++;
        if (best < 0.99 * cell && ((double)B.safe[i] + 2.0) * B.safe_unit < 0.5 * best) loose++;
    }
    if (loose) printf("  %d safe radii looser than half the nearest distance\n", loose);
    return bad + loose;
}

static int build_with(uint32_t n, float cell, uint32_t cells_max) {
    memcpy(ox, px, n * sizeof(float));
    memcpy(oy, py, n * sizeof(float));
    memcpy(oz, pz, n * sizeof(float));
    int e = bins_build(&B, px, py, pz, n, store.cell_start, store.cursor, cells_max, cell);
    if (e == CORE_OK && with_safe) {
        e = bins_attach_safe(&B, safe);
        if (e == CORE_OK && n <= 6000 && check_safe_radii(n) != 0) {
            printf("  safe radii too large\n");
            e = -100;
        }
    }
    return e;
}

static int build(uint32_t n, float cell) { return build_with(n, cell, BINS_CELLS_MAX); }

// Checks one query cold, with a good, a bad and a stale hint, and capped; returns failures.
static int check_query(uint32_t n, float qx, float qy, float qz) {
    int bad = 0;
    float want = bins_nearest_brute(&B, qx, qy, qz);
    double want_d = brute_double(n, qx, qy, qz);
    float got = bins_nearest(&B, qx, qy, qz, INFINITY, NULL);
    if (got != want || fabs((double)got - want_d) > 2e-6 * want_d + 1e-30) {
        if (bad++ < 3) printf("  query (%g %g %g): got %.9g, brute %.9g, double %.12g\n", qx, qy, qz, got, want, want_d);
    }
    // Cold with an out-hint: the index returned must be a point at that distance.
    uint32_t h = BINS_NO_HINT;
    float g2 = bins_nearest(&B, qx, qy, qz, INFINITY, &h);
    if (g2 != want || h >= n) bad++;
    else {
        float dx = B.x[h] - qx, dy = B.y[h] - qy, dz = B.z[h] - qz;
        if (sqrtf(dx * dx + dy * dy + dz * dz) != want) bad++;
    }
    // Good hint (the answer itself), bad hint (a random point), stale hints (out of range).
    uint32_t good = h, far = (uint32_t)(rng_unit() * n), stale = n + 7u, none = BINS_NO_HINT;
    if (bins_nearest(&B, qx, qy, qz, INFINITY, &good) != want) bad++;
    if (bins_nearest(&B, qx, qy, qz, INFINITY, &far) != want) bad++;
    if (bins_nearest(&B, qx, qy, qz, INFINITY, &stale) != want) bad++;
    if (bins_nearest(&B, qx, qy, qz, INFINITY, &none) != want) bad++;
    // Capped at a fraction, at, and beyond the true distance: min(true, r_max), hint untouched when capped.
    const float caps[4] = {0.0f, want * 0.5f, want, want * 2.0f + 0.1f};
    for (int k = 0; k < 4; k++) {
        uint32_t hc = 12345u % n;
        float r = caps[k];
        float gc = bins_nearest(&B, qx, qy, qz, r, &hc);
        float expect = want < r ? want : r;
        if (gc != expect) {
            if (bad++ < 3) printf("  capped r=%g: got %.9g want %.9g\n", r, gc, expect);
        }
    }
    return bad;
}

static int check_queries_around(uint32_t n, uint32_t nq, double lo[3], double hi[3]) {
    int bad = 0;
    for (uint32_t k = 0; k < nq; k++)
        bad += check_query(n, rng_range(lo[0], hi[0]), rng_range(lo[1], hi[1]), rng_range(lo[2], hi[2]));
    return bad;
}

static int cmp_xyz(const void *a, const void *b) {
    const float *p = a, *q = b;
    for (int k = 0; k < 3; k++)
        if (p[k] != q[k]) return p[k] < q[k] ? -1 : 1;
    return 0;
}

// Every input point is present exactly once after the permutation, and each sits in its cell's box.
static int check_permutation(uint32_t n) {
    static float a[NMAX][3], b[NMAX][3];
    for (uint32_t i = 0; i < n; i++) {
        a[i][0] = ox[i]; a[i][1] = oy[i]; a[i][2] = oz[i];
        b[i][0] = B.x[i]; b[i][1] = B.y[i]; b[i][2] = B.z[i];
    }
    qsort(a, n, sizeof a[0], cmp_xyz);
    qsort(b, n, sizeof b[0], cmp_xyz);
    int bad = memcmp(a, b, n * sizeof a[0]) != 0;
    uint32_t cells = B.nx * B.ny * B.nz;
    if (B.cell_start[0] != 0 || B.cell_start[cells] != n) bad++;
    for (uint32_t c = 0; c < cells && !bad; c++) {
        uint32_t ix = c % B.nx, iy = (c / B.nx) % B.ny, iz = c / (B.nx * B.ny);
        if (B.cell_start[c] > B.cell_start[c + 1]) bad++;
        for (uint32_t i = B.cell_start[c]; i < B.cell_start[c + 1]; i++) {
            double s = B.slack;
            double x0 = B.lo[0] + (double)ix * B.cell[0], y0 = B.lo[1] + (double)iy * B.cell[1], z0 = B.lo[2] + (double)iz * B.cell[2];
            // The first and last cells along an axis also hold the points beyond the grid's box
            // (strays outside the bulk), clamped into them.
            if ((ix > 0 && B.x[i] < x0 - s) || (ix + 1 < B.nx && B.x[i] > x0 + B.cell[0] + s)) bad++;
            if ((iy > 0 && B.y[i] < y0 - s) || (iy + 1 < B.ny && B.y[i] > y0 + B.cell[1] + s)) bad++;
            if ((iz > 0 && B.z[i] < z0 - s) || (iz + 1 < B.nz && B.z[i] > z0 + B.cell[2] + s)) bad++;
        }
    }
    return bad;
}

static void random_volume(void) {
    rng_seed(1);
    const uint32_t n = 5000;
    for (uint32_t i = 0; i < n; i++) {
        px[i] = rng_range(-20, 30); py[i] = rng_range(-5, 15); pz[i] = rng_range(0, 25);
    }
    CHECK(build(n, 0.0f) == CORE_OK);
    CHECK(check_permutation(n) == 0);
    CHECK(B.nx * B.ny * B.nz <= BINS_CELLS_MAX && B.nz > 1);
    double lo[3] = {-30, -15, -10}, hi[3] = {40, 25, 35};
    CHECK(check_queries_around(n, 3000, lo, hi) == 0);
}

static void clustered_volume(void) {
    // Dense clusters in a mostly empty box: many empty cells between them.
    rng_seed(2);
    const uint32_t n = 8000;
    for (uint32_t i = 0; i < n; i++) {
        int k = (int)(rng_unit() * 4);
        px[i] = rng_range(k * 30, k * 30 + 1); py[i] = rng_range(-0.5, 0.5) + (float)(k * 7); pz[i] = rng_range(0, 2);
    }
    CHECK(build(n, 0.0f) == CORE_OK);
    CHECK(check_permutation(n) == 0);
    double lo[3] = {-10, -10, -10}, hi[3] = {110, 35, 12};
    CHECK(check_queries_around(n, 2000, lo, hi) == 0);
}

static void grid_with_duplicates(void) {
    rng_seed(3);
    uint32_t n = 0;
    for (int i = 0; i < 12; i++)
        for (int j = 0; j < 10; j++)
            for (int k = 0; k < 8; k++)
                for (int rep = 0; rep < 3; rep++) {
                    px[n] = (float)i; py[n] = (float)j; pz[n] = (float)k;
                    n++;
                }
    CHECK(build(n, 0.0f) == CORE_OK);
    CHECK(check_permutation(n) == 0);
    int bad = 0;
    for (int i = -1; i <= 12; i++) // on the points, and half-way between (equidistant ties)
        for (int j = -1; j <= 10; j++) {
            bad += check_query(n, (float)i, (float)j, 3.0f);
            bad += check_query(n, (float)i + 0.5f, (float)j + 0.5f, 3.5f);
        }
    CHECK(bins_nearest(&B, 4.0f, 5.0f, 6.0f, INFINITY, NULL) == 0.0f);
    double lo[3] = {-3, -3, -3}, hi[3] = {14, 12, 10};
    bad += check_queries_around(n, 1000, lo, hi);
    CHECK(bad == 0);
}

static void points_on_cell_borders(void) {
    // Cell size forced to 1 mm and every point on an integer coordinate: each lies on a border.
    rng_seed(4);
    const uint32_t n = 3000;
    for (uint32_t i = 0; i < n; i++) {
        px[i] = (float)(int)rng_range(0, 20); py[i] = (float)(int)rng_range(0, 20); pz[i] = (float)(int)rng_range(0, 6);
    }
    CHECK(build(n, 1.0f) == CORE_OK);
    CHECK(B.cell[0] == 1.0f && B.cell[1] == 1.0f && B.cell[2] == 1.0f);
    CHECK(check_permutation(n) == 0);
    int bad = 0;
    for (int i = 0; i < 400; i++) // queries on borders too
        bad += check_query(n, (float)(int)rng_range(-2, 22), (float)(int)rng_range(-2, 22) + 0.5f, (float)(int)rng_range(-1, 7));
    double lo[3] = {-2, -2, -2}, hi[3] = {22, 22, 8};
    bad += check_queries_around(n, 1000, lo, hi);
    CHECK(bad == 0);
}

static void single_point(void) {
    rng_seed(5);
    px[0] = 3.25f; py[0] = -1.5f; pz[0] = 7.0f;
    CHECK(build(1, 0.0f) == CORE_OK);
    CHECK(B.nx == 1 && B.ny == 1 && B.nz == 1);
    CHECK(bins_nearest(&B, 3.25f, -1.5f, 7.0f, INFINITY, NULL) == 0.0f);
    CHECK_NEAR(bins_nearest(&B, 6.25f, 2.5f, 7.0f, INFINITY, NULL), 5.0, 1e-6);
    double lo[3] = {-1000, -1000, -1000}, hi[3] = {1000, 1000, 1000};
    CHECK(check_queries_around(1, 500, lo, hi) == 0);
}

static void all_coincident(void) {
    rng_seed(6);
    const uint32_t n = 500;
    for (uint32_t i = 0; i < n; i++) { px[i] = 1.0f; py[i] = 2.0f; pz[i] = 3.0f; }
    CHECK(build(n, 0.0f) == CORE_OK);
    CHECK(B.nx * B.ny * B.nz == 1);
    CHECK(check_permutation(n) == 0);
    double lo[3] = {-10, -10, -10}, hi[3] = {10, 10, 10};
    CHECK(check_queries_around(n, 500, lo, hi) == 0);
}

static void line_and_plane(void) {
    rng_seed(7);
    const uint32_t n = 4000;
    for (uint32_t i = 0; i < n; i++) { // a line along x, then the same count on the plane z = 2
        float t = rng_range(0, 100);
        px[i] = t; py[i] = 0.5f * t; pz[i] = -1.0f;
    }
    CHECK(build(n, 0.0f) == CORE_OK);
    CHECK(check_permutation(n) == 0);
    double lo[3] = {-10, -10, -10}, hi[3] = {110, 60, 10};
    CHECK(check_queries_around(n, 1500, lo, hi) == 0);
    for (uint32_t i = 0; i < n; i++) { px[i] = rng_range(0, 50); py[i] = rng_range(0, 50); pz[i] = 2.0f; }
    CHECK(build(n, 0.0f) == CORE_OK);
    CHECK(B.nz == 1 && B.nx > 10 && B.ny > 10);
    CHECK(check_permutation(n) == 0);
    CHECK(check_queries_around(n, 1500, lo, hi) == 0);
}

static void thin_grid_2p5d(void) {
    // A 0.5 mm grid over 60 x 40 mm whose surface varies only 3 mm in z (a machined part seen from above).
    rng_seed(8);
    uint32_t n = 0;
    for (int i = 0; i <= 120; i++)
        for (int j = 0; j <= 80; j++) {
            float x = 0.5f * (float)i, y = 0.5f * (float)j;
            px[n] = x; py[n] = y;
            pz[n] = 1.5f + 1.5f * (float)sin(x * 0.2) * (float)cos(y * 0.15) + rng_range(-0.01, 0.01);
            n++;
        }
    CHECK(build(n, 0.0f) == CORE_OK);
    CHECK(check_permutation(n) == 0);
    // Cells are sized for the area (~BINS_POINTS_PER_CELL points per column), not the thin volume:
    // one layer of columns across the 3 mm.
    double cell_area = sqrt(60.0 * 40.0 * BINS_POINTS_PER_CELL / n);
    CHECK_NEAR(B.cell[0], cell_area, 0.15 * cell_area);
    CHECK(B.cell[1] == B.cell[0]);
    CHECK(B.nz == 1);
    double lo[3] = {-2, -2, -1}, hi[3] = {62, 42, 4};
    CHECK(check_queries_around(n, 4000, lo, hi) == 0);
}

static void queries_one_metre_away(void) {
    rng_seed(9);
    const uint32_t n = 6000;
    for (uint32_t i = 0; i < n; i++) { px[i] = rng_range(-30, 30); py[i] = rng_range(-20, 20); pz[i] = rng_range(-1, 1); }
    CHECK(build(n, 0.0f) == CORE_OK);
    int bad = 0;
    const float far[6][3] = {{1000, 0, 0}, {-1000, 3, 0}, {0, 1000, 0}, {5, -1000, 0}, {0, 0, 1000}, {-700, 700, -700}};
    for (int k = 0; k < 6; k++) bad += check_query(n, far[k][0], far[k][1], far[k][2]);
    double lo[3] = {-1000, -1000, -1000}, hi[3] = {1000, 1000, 1000};
    bad += check_queries_around(n, 300, lo, hi);
    CHECK(bad == 0);
}

static void few_cells_allowed(void) {
    // cells_max far below what the density wants: the cell grows and queries stay exact.
    rng_seed(10);
    const uint32_t n = 3000;
    for (uint32_t i = 0; i < n; i++) { px[i] = rng_range(0, 40); py[i] = rng_range(0, 40); pz[i] = rng_range(0, 40); }
    CHECK(build_with(n, 0.0f, 7) == CORE_OK);
    CHECK(B.nx * B.ny * B.nz <= 7);
    CHECK(check_permutation(n) == 0);
    double lo[3] = {-5, -5, -5}, hi[3] = {45, 45, 45};
    CHECK(check_queries_around(n, 500, lo, hi) == 0);
}

static void flat_block_path(void) {
    // The 2 x 2 block path of flat grids (B.block): dense patches whose runs overflow the 8-point
    // windows (tails), windows shifted at the end of the array, queries exactly on cell faces and
    // block faces, high above the surface (the ball leaves the block: general search), and the
    // smallest flat set that takes the path (8 points).
    rng_seed(11);
    uint32_t n = 0;
    for (int i = 0; i < 40; i++) // a sparse 1 mm grid over 40 x 30 mm, z within 0.5 mm
        for (int j = 0; j < 30; j++) {
            px[n] = (float)i; py[n] = (float)j; pz[n] = rng_range(0, 0.5);
            n++;
        }
    for (int k = 0; k < 600; k++) { // two dense patches: dozens of points per column
        px[n] = rng_range(10, 12); py[n] = rng_range(10, 12); pz[n] = rng_range(0, 0.5);
        n++;
        px[n] = rng_range(38, 39); py[n] = rng_range(28, 29); pz[n] = rng_range(0, 0.5);
        n++;
    }
    CHECK(build(n, 0.0f) == CORE_OK);
    CHECK(B.block == 1 && B.nz == 1);
    CHECK(check_permutation(n) == 0);
    int bad = 0;
    for (int i = 0; i <= 4 * (int)B.nx; i++) // on every cell face and half-way, across rows
        for (int j = 0; j < 6; j++) {
            float x = B.lo[0] + 0.25f * (float)i * B.cell[0] - 0.5f, y = B.lo[1] + (float)j * 6.0f;
            bad += check_query(n, x, y, 0.25f);
            bad += check_query(n, x, (float)j * B.cell[1] + B.lo[1], 3.0f);
        }
    double lo[3] = {-3, -3, -2}, hi[3] = {43, 33, 3};
    bad += check_queries_around(n, 3000, lo, hi);
    double plo[3] = {9.5, 9.5, -0.5}, phi[3] = {12.5, 12.5, 1}; // inside the dense patch
    bad += check_queries_around(n, 1000, plo, phi);
    double elo[3] = {37, 27, -0.5}, ehi[3] = {40, 30, 1}; // the patch at the end of the array
    bad += check_queries_around(n, 1000, elo, ehi);
    CHECK(bad == 0);
    for (uint32_t i = 0; i < 8; i++) { px[i] = (float)(i % 4); py[i] = (float)(i / 4) * 3.0f; pz[i] = 0.1f * (float)i; }
    CHECK(build(8, 0.0f) == CORE_OK);
    double slo[3] = {-2, -2, -2}, shi[3] = {6, 6, 2};
    CHECK(check_queries_around(8, 1000, slo, shi) == 0);
}

static void many_equals_single(void) {
    // bins_nearest_many is bins_nearest in a loop, bit for bit, with and without hints (the hints
    // left behind equal too), capped and not, on a flat grid (block path) and a volume (general).
    static float qx[3000], qy[3000], qz[3000], d[3000];
    static uint32_t h1[3000], h2[3000];
    for (int pass = 0; pass < 2; pass++) {
        rng_seed(12 + pass);
        const uint32_t n = 4000;
        for (uint32_t i = 0; i < n; i++) {
            px[i] = rng_range(0, 40); py[i] = rng_range(0, 30); pz[i] = pass ? rng_range(0, 30) : rng_range(0, 0.3);
        }
        CHECK(build(n, 0.0f) == CORE_OK);
        CHECK(B.block == (pass ? 0u : 1u));
        for (uint32_t k = 0; k < 3000; k++) {
            qx[k] = rng_range(-5, 45); qy[k] = rng_range(-5, 35); qz[k] = rng_range(-2, pass ? 32 : 2);
            h1[k] = h2[k] = (k % 3) ? (uint32_t)(rng_unit() * n) : BINS_NO_HINT;
        }
        qz[17] = NAN;
        int bad = 0;
        const float caps[2] = {INFINITY, 0.4f};
        for (int c = 0; c < 2; c++) {
            bins_nearest_many(&B, qx, qy, qz, 3000, caps[c], NULL, d);
            for (uint32_t k = 0; k < 3000; k++) {
                float want = bins_nearest(&B, qx[k], qy[k], qz[k], caps[c], NULL);
                bad += memcmp(&want, &d[k], sizeof want) != 0;
            }
            bins_nearest_many(&B, qx, qy, qz, 3000, caps[c], h1, d);
            for (uint32_t k = 0; k < 3000; k++) {
                float want = bins_nearest(&B, qx[k], qy[k], qz[k], caps[c], &h2[k]);
                bad += memcmp(&want, &d[k], sizeof want) != 0 || h1[k] != h2[k];
            }
        }
        CHECK(isnan(d[17]));
        // Hints near but often not at the answer: each query moved by a fraction of a cell, started
        // from the unmoved query's nearest (a fit's next pose); many, single and brute force agree.
        for (uint32_t k = 0; k < 3000; k++) h2[k] = h1[k];
        for (uint32_t k = 0; k < 3000; k++) {
            qx[k] += 0.4f * B.cell[0] * (float)(rng_unit() - 0.5);
            qy[k] += 0.4f * B.cell[0] * (float)(rng_unit() - 0.5);
            qz[k] += 0.1f * (float)(rng_unit() - 0.5);
        }
        bins_nearest_many(&B, qx, qy, qz, 3000, INFINITY, h1, d);
        for (uint32_t k = 0; k < 3000; k++) {
            float want = bins_nearest(&B, qx[k], qy[k], qz[k], INFINITY, &h2[k]);
            bad += memcmp(&want, &d[k], sizeof want) != 0 || h1[k] != h2[k];
            if (k != 17) bad += want != bins_nearest_brute(&B, qx[k], qy[k], qz[k]);
        }
        CHECK(bad == 0);
    }
}

static void build_errors(void) {
    for (int i = 0; i < 10; i++) { px[i] = (float)i; py[i] = 0; pz[i] = 0; }
    CHECK(bins_build(&B, px, py, pz, 0, store.cell_start, store.cursor, BINS_CELLS_MAX, 0) == CORE_ERR_EMPTY);
    CHECK(bins_build(NULL, px, py, pz, 10, store.cell_start, store.cursor, BINS_CELLS_MAX, 0) == CORE_ERR_ARG);
    CHECK(bins_build(&B, NULL, py, pz, 10, store.cell_start, store.cursor, BINS_CELLS_MAX, 0) == CORE_ERR_ARG);
    CHECK(bins_build(&B, px, py, pz, 10, NULL, store.cursor, BINS_CELLS_MAX, 0) == CORE_ERR_ARG);
    CHECK(bins_build(&B, px, py, pz, 10, store.cell_start, NULL, BINS_CELLS_MAX, 0) == CORE_ERR_ARG);
    CHECK(bins_build(&B, px, py, pz, 10, store.cell_start, store.cursor, 0, 0) == CORE_ERR_ARG);
    CHECK(bins_build(&B, px, py, pz, 10, store.cell_start, store.cursor, BINS_CELLS_MAX, -1.0f) == CORE_ERR_ARG);
    CHECK(bins_build(&B, px, py, pz, 10, store.cell_start, store.cursor, BINS_CELLS_MAX, NAN) == CORE_ERR_ARG);
    // A NaN (or infinity) anywhere is refused before anything is permuted.
    for (int i = 0; i < 10; i++) px[i] = (float)(9 - i);
    py[7] = NAN;
    CHECK(bins_build(&B, px, py, pz, 10, store.cell_start, store.cursor, BINS_CELLS_MAX, 0) == CORE_ERR_NAN);
    int moved = 0;
    for (int i = 0; i < 10; i++) moved += px[i] != (float)(9 - i);
    CHECK(moved == 0);
    py[7] = 0;
    pz[3] = INFINITY;
    CHECK(bins_build(&B, px, py, pz, 10, store.cell_start, store.cursor, BINS_CELLS_MAX, 0) == CORE_ERR_NAN);
    pz[3] = 0;
    CHECK(bins_build(&B, px, py, pz, 10, store.cell_start, store.cursor, BINS_CELLS_MAX, 0) == CORE_OK);
    // A non-finite query has no distance.
    CHECK(isnan(bins_nearest(&B, NAN, 0, 0, INFINITY, NULL)));
    CHECK(isnan(bins_nearest(&B, 0, INFINITY, 0, INFINITY, NULL)));
}

static void safe_radii_attach_errors(void) {
    for (int i = 0; i < 10; i++) { px[i] = (float)i; py[i] = 0; pz[i] = 0; }
    CHECK(build(10, 0.0f) == CORE_OK);
    CHECK(bins_attach_safe(NULL, safe) == CORE_ERR_ARG);
    CHECK(bins_attach_safe(&B, NULL) == CORE_ERR_ARG);
    CHECK(bins_attach_safe(&B, safe) == CORE_OK);
    // Unit spacing on a line: every radius is just under 0.5, never over.
    for (int i = 0; i < 10; i++) CHECK(B.safe[i] * B.safe_unit <= 0.5f && B.safe[i] * B.safe_unit > 0.45f);
    CHECK(build(10, 0.0f) == CORE_OK);
    CHECK(with_safe || B.safe == NULL); // a rebuild drops the table
}

// Each case runs twice: plain, then with safe radii attached (the shortcut paths must stay exact).
// The fullest cell of the grid.
static uint32_t cell_points_max(void) {
    uint32_t most = 0;
    for (uint32_t c = 0; c < B.nx * B.ny * B.nz; c++)
        if (B.cell_start[c + 1] - B.cell_start[c] > most) most = B.cell_start[c + 1] - B.cell_start[c];
    return most;
}

// The thin grid with a few stray points far off it (a missing return at (0, 0, 0) 100 mm below, a
// reflection 300 mm above and 500 mm aside): the cells stay sized for the surface, one layer of
// columns of a few points (sized for the box the strays stretch, a cell held hundreds and every
// query scanned them), and every query is still exact.
static void grid_with_strays(void) {
    uint32_t n = 0;
    for (int i = 0; i <= 120; i++)
        for (int j = 0; j <= 80; j++) {
            px[n] = 0.5f * (float)i, py[n] = 0.5f * (float)j, pz[n] = 100.0f + 0.5f * (float)sin(0.1 * i);
            n++;
        }
    const float strays[3][3] = {{0.0f, 0.0f, 0.0f}, {30.0f, 20.0f, 400.0f}, {530.0f, -10.0f, 100.0f}};
    for (int s = 0; s < 3; s++) px[n] = strays[s][0], py[n] = strays[s][1], pz[n] = strays[s][2], n++;
    CHECK(build(n, 0.0f) == CORE_OK);
    CHECK(check_permutation(n) == 0);
    printf("  %u points + 3 strays: %u x %u x %u cells of %.3f mm, at most %u points in one\n", n - 3u, B.nx, B.ny,
           B.nz, (double)B.cell[0], cell_points_max());
    CHECK(B.nz == 1);
    CHECK(cell_points_max() <= 4u * (uint32_t)BINS_POINTS_PER_CELL);
    double lo[3] = {-5, -15, -5}, hi[3] = {540, 45, 410};
    CHECK(check_queries_around(n, 2000, lo, hi) == 0);
    double near_lo[3] = {-1, -1, 98}, near_hi[3] = {61, 41, 102};
    CHECK(check_queries_around(n, 2000, near_lo, near_hi) == 0);
}

// Strays so far out (2 m below and 3 m aside of a 50 mm patch) that cells sized for their box would
// need ~10^6 columns: the grid covers the patch's box, cells sized for its density (not grown to fit
// cells_max), the strays clamped into the outermost cells, which reach out to infinity; queries near
// the patch, near the strays and in between stay exact.
static void far_strays_outside_grid(void) {
    uint32_t n = 0;
    for (int i = 0; i <= 100; i++)
        for (int j = 0; j <= 60; j++) {
            px[n] = 0.5f * (float)i, py[n] = 0.5f * (float)j, pz[n] = 0.3f * (float)cos(0.2 * j);
            n++;
        }
    const float strays[4][3] = {{0.0f, 0.0f, -2000.0f}, {3000.0f, 10.0f, 5.0f}, {-1500.0f, -900.0f, 40.0f},
                                {25.0f, 15.0f, 0.0f}};
    for (int s = 0; s < 4; s++) px[n] = strays[s][0], py[n] = strays[s][1], pz[n] = strays[s][2], n++;
    CHECK(build(n, 0.0f) == CORE_OK);
    CHECK(check_permutation(n) == 0);
    printf("  %u points + 4 far strays: %u x %u x %u cells of %.3f mm, at most %u points in one\n", n - 4u, B.nx,
           B.ny, B.nz, (double)B.cell[0], cell_points_max());
    CHECK(B.cell[0] < 1.5f); // sized for the patch (0.5 mm spacing), not for a 4.5 m box
    CHECK(cell_points_max() <= 4u * (uint32_t)BINS_POINTS_PER_CELL);
    double near_lo[3] = {-2, -2, -2}, near_hi[3] = {52, 32, 2};
    CHECK(check_queries_around(n, 2000, near_lo, near_hi) == 0);
    double lo[3] = {-1600, -1000, -2100}, hi[3] = {3100, 100, 100};
    CHECK(check_queries_around(n, 2000, lo, hi) == 0);
}

// A volume cloud (a 20 mm cube of random points) with strays 1 m off along each axis: the general
// search (not the flat block path) prunes by cell boxes whose outermost cells are unbounded.
static void volume_with_strays(void) {
    rng_seed(5);
    uint32_t n = 0;
    for (; n < 6000u; n++) px[n] = rng_range(0, 20), py[n] = rng_range(0, 20), pz[n] = rng_range(0, 20);
    const float strays[6][3] = {{1000, 10, 10}, {-1000, 10, 10}, {10, 1000, 10}, {10, -1000, 10}, {10, 10, 1000}, {10, 10, -1000}};
    for (int s = 0; s < 6; s++) px[n] = strays[s][0], py[n] = strays[s][1], pz[n] = strays[s][2], n++;
    CHECK(build(n, 0.0f) == CORE_OK);
    CHECK(check_permutation(n) == 0);
    CHECK(B.nz > 1 && B.cell[0] < 3.0f);
    double near_lo[3] = {-3, -3, -3}, near_hi[3] = {23, 23, 23};
    CHECK(check_queries_around(n, 2000, near_lo, near_hi) == 0);
    double lo[3] = {-1100, -1100, -1100}, hi[3] = {1100, 1100, 1100};
    CHECK(check_queries_around(n, 2000, lo, hi) == 0);
}

#define CASES(X) X(grid_with_strays) X(far_strays_outside_grid) X(volume_with_strays) X(random_volume) X(clustered_volume) X(grid_with_duplicates) X(points_on_cell_borders) \
    X(single_point) X(all_coincident) X(line_and_plane) X(thin_grid_2p5d) X(queries_one_metre_away)   \
    X(few_cells_allowed) X(flat_block_path) X(many_equals_single)
#define SAFE_VARIANT(c) static void c##_safe(void) { with_safe = 1; c(); with_safe = 0; }
CASES(SAFE_VARIANT)
#define RUN_PLAIN(c) RUN(c);
#define RUN_SAFE(c) RUN(c##_safe);

int main(void) {
    CASES(RUN_PLAIN)
    RUN(build_errors);
    RUN(safe_radii_attach_errors);
    CASES(RUN_SAFE)
    CHECK_EXIT();
}
