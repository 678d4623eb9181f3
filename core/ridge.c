// The swept ridge surface and its area sampling (paper section 5.2). The surface is the tensor-product
// cubic B-spline over RIDGE_ROWS rows of the profile's control points; each row is the profile placed
// in the plane perpendicular to the trajectory, so S(u, v) = C(v) + y(u) B(v) + z(u) N(v), with C, B,
// N the B-spline curves over the rows' origins and frame axes: evaluated that way, one profile point
// and one row frame per sample. On the fuller side (0 < s < RIDGE_S_MAX) the profile y(u), z(u) is
// rational (ridge_profile_weights): the rows' weights are all 1, so the surface is the NURBS of
// weights w_i (profile) x 1 (rows). Contracts in ridge.h.
#include "ridge.h"  // ridge_sample, ridge_shape, ridge_template
#include "spline.h" // spline_basis, spline_greville
#include "fmath.h"  // fm_sqrtf, fm_isfinite, fm_absf
#include "geom.h"   // vec3_dot
#include "check.h"  // CORE_ASSERT
#include <stddef.h> // NULL

// Simpson steps of the trajectory arclength table (a quadratic's speed is smooth: 64 steps keep
// the equal-arclength rows within ~1e-6 of the length of each other).
#define TRAJ_STEPS 64u
// Chords per profile span in the table from which the dense polyline is placed at equal arclength.
#define PROFILE_FINE_PER_SPAN 32u
#define PROFILE_FINE (PROFILE_FINE_PER_SPAN * (RIDGE_PROFILE_CPS - 3u))
// The fine table lives in the template's weight array until the samples are written.
_Static_assert(TEMPLATE_POINTS_MAX >= PROFILE_FINE + 1u, "weight[] doubles as the profile's fine table");
_Static_assert(TEMPLATE_POINTS_MAX >= RIDGE_PROFILE_SAMPLES_MAX, "x[], y[] hold the envelope while it is built");
_Static_assert(TEMPLATE_POINTS_MAX <= 65536u, "row_start's k * m must fit 32 bits");
// A trajectory slower than this fraction of its chord per unit parameter somewhere has (nearly) a cusp.
#define TRAJ_SPEED_MIN_OVER_CHORD 0.05f

void ridge_shape_straight(ridge_shape *s, float h, float w, float a, float len) {
    if (!s) return;
    s->h = h;
    s->w = w;
    s->a = a;
    s->s = 0.0f;
    for (uint32_t i = 0u; i < 3u; i++) {
        s->c1[i] = 0.0f;
        s->c2[i] = 0.0f;
        s->c3[i] = 0.0f;
    }
    s->c1[0] = -0.5f * len;
    s->c3[0] = 0.5f * len;
    s->k = 0.0f;
    s->probe = RIDGE_PROBE_SURFACE;
    s->tip_r = 0.0f;
}

// The trajectory Q(s) = A + B s + C s^2 (the quadratic Bezier through c1, c2 at s = 1/2, c3), the
// rows (origin and axes, per coordinate), and its arclength table.
typedef struct traj {
    float A[3], B[3], C[3];
    float org[3][RIDGE_ROWS]; // row origins: the cubic B-spline control points reproducing Q exactly
    float ax_b[3][RIDGE_ROWS]; // row's y axis B = N x T
    float ax_n[3][RIDGE_ROWS]; // row's z axis N: local z made perpendicular to T
    float cum[TRAJ_STEPS + 1u];
} traj;


static float traj_speed(const traj *tr, float s) {
    float d[3];
    for (uint32_t c = 0u; c < 3u; c++) d[c] = tr->B[c] + 2.0f * tr->C[c] * s;
    return fm_sqrtf(vec3_dot(d, d));
}

static core_err traj_build(const ridge_shape *sh, traj *tr) {
    float chord2 = 0.0f;
    for (uint32_t c = 0u; c < 3u; c++) {
        float q = 2.0f * sh->c2[c] - 0.5f * (sh->c1[c] + sh->c3[c]); // Bezier middle control point
        tr->A[c] = sh->c1[c];
        tr->B[c] = 2.0f * (q - sh->c1[c]);
        tr->C[c] = sh->c1[c] - 2.0f * q + sh->c3[c];
        float d = sh->c3[c] - sh->c1[c];
        chord2 += d * d;
    }
    if (!(chord2 > 0.0f)) return CORE_ERR_ARG;
    // Slowest point of the curve: |Q'(s)|^2 = |B|^2 + 4 (B.C) s + 4 |C|^2 s^2, minimal at s*.
    float cc = vec3_dot(tr->C, tr->C), s_min = 0.0f;
    if (cc > 0.0f) s_min = fm_clampf(-vec3_dot(tr->B, tr->C) / (2.0f * cc), 0.0f, 1.0f);
    const float chord = fm_sqrtf(chord2);
    if (!(traj_speed(tr, s_min) > TRAJ_SPEED_MIN_OVER_CHORD * chord) ||
        !(traj_speed(tr, 0.0f) > TRAJ_SPEED_MIN_OVER_CHORD * chord) ||
        !(traj_speed(tr, 1.0f) > TRAJ_SPEED_MIN_OVER_CHORD * chord))
        return CORE_ERR_ARG;
    // c1 == c2 or c2 == c3 with c1 != c3 still gives a regular curve through them; coincident
    // points are refused as the contract says.
    float d12 = 0.0f, d23 = 0.0f;
    for (uint32_t c = 0u; c < 3u; c++) {
        d12 += (sh->c2[c] - sh->c1[c]) * (sh->c2[c] - sh->c1[c]);
        d23 += (sh->c3[c] - sh->c2[c]) * (sh->c3[c] - sh->c2[c]);
    }
    if (!(d12 > 0.0f) || !(d23 > 0.0f)) return CORE_ERR_ARG;
    for (uint32_t j = 0u; j < RIDGE_ROWS; j++) {
        // Control points from the blossom of Q at the knots k_{j+1..j+3}: the cubic B-spline then
        // equals Q for every v (polynomial reproduction), so C(v) = Q(v).
        float k1 = spline_knot(RIDGE_ROWS, j + 1u), k2 = spline_knot(RIDGE_ROWS, j + 2u),
              k3 = spline_knot(RIDGE_ROWS, j + 3u);
        float g = (k1 + k2 + k3) / 3.0f, g2 = (k1 * k2 + k1 * k3 + k2 * k3) / 3.0f;
        float T[3];
        for (uint32_t c = 0u; c < 3u; c++) {
            tr->org[c][j] = tr->A[c] + tr->B[c] * g + tr->C[c] * g2;
            T[c] = tr->B[c] + 2.0f * tr->C[c] * g;
        }
        float tl = fm_sqrtf(vec3_dot(T, T));
        for (uint32_t c = 0u; c < 3u; c++) T[c] /= tl;
        if (fm_absf(T[2]) > RIDGE_TANGENT_Z_MAX) return CORE_ERR_ARG;
        float Nv[3] = {-T[2] * T[0], -T[2] * T[1], 1.0f - T[2] * T[2]};
        float nl = fm_sqrtf(vec3_dot(Nv, Nv));
        for (uint32_t c = 0u; c < 3u; c++) Nv[c] /= nl;
        float Bv[3] = {Nv[1] * T[2] - Nv[2] * T[1], Nv[2] * T[0] - Nv[0] * T[2], Nv[0] * T[1] - Nv[1] * T[0]};
        for (uint32_t c = 0u; c < 3u; c++) {
            tr->ax_n[c][j] = Nv[c];
            tr->ax_b[c][j] = Bv[c];
        }
    }
    tr->cum[0] = 0.0f;
    const float ds = 1.0f / (float)TRAJ_STEPS;
    for (uint32_t i = 0u; i < TRAJ_STEPS; i++) {
        float s0 = (float)i * ds;
        float seg = (traj_speed(tr, s0) + 4.0f * traj_speed(tr, s0 + 0.5f * ds) + traj_speed(tr, s0 + ds)) * ds / 6.0f;
        tr->cum[i + 1u] = tr->cum[i] + seg;
    }
    return CORE_OK;
}

// Parameter v where the trajectory's arclength from c1 is sigma (linear between table entries).
static float traj_param_at(const traj *tr, float sigma) {
    uint32_t lo = 0u, hi = TRAJ_STEPS;
    while (hi - lo > 1u) { // bisection: log2(TRAJ_STEPS) passes
        uint32_t mid = (lo + hi) / 2u;
        if (tr->cum[mid] <= sigma) lo = mid;
        else hi = mid;
    }
    float d = tr->cum[lo + 1u] - tr->cum[lo];
    float f = d > 0.0f ? fm_clampf((sigma - tr->cum[lo]) / d, 0.0f, 1.0f) : 0.0f;
    return ((float)lo + f) / (float)TRAJ_STEPS;
}

// C, B, N and their v-derivatives at v.
typedef struct row_frame {
    float C[3], dC[3], B[3], dB[3], N[3], dN[3];
} row_frame;

static void traj_frame(const traj *tr, float v, row_frame *fr) {
    float Nb[SPLINE_ORDER], dNb[SPLINE_ORDER];
    uint32_t f = spline_basis(RIDGE_ROWS, v, Nb, dNb);
    for (uint32_t c = 0u; c < 3u; c++) {
        fr->C[c] = fr->dC[c] = fr->B[c] = fr->dB[c] = fr->N[c] = fr->dN[c] = 0.0f;
        for (uint32_t r = 0u; r < SPLINE_ORDER; r++) {
            fr->C[c] += Nb[r] * tr->org[c][f + r];
            fr->dC[c] += dNb[r] * tr->org[c][f + r];
            fr->B[c] += Nb[r] * tr->ax_b[c][f + r];
            fr->dB[c] += dNb[r] * tr->ax_b[c][f + r];
            fr->N[c] += Nb[r] * tr->ax_n[c][f + r];
            fr->dN[c] += dNb[r] * tr->ax_n[c][f + r];
        }
    }
}

#define PROFILE_SPANS (RIDGE_PROFILE_CPS - 3u)

// The swept profile as a polyline with its cumulative arclength; `exact` when it is the undilated
// B-spline, whose vertices then also carry their curve parameter t (samples go back to the curve).
// The curve itself is kept per span in power form (from the spans' Bezier points), so the ~500
// evaluations a sample takes cost a Horner step each instead of a Cox-de Boor recurrence.
// A rational profile (ridge_profile_weights) keeps the power forms of the weighted coordinates and of
// the weight (pw) and divides.
typedef struct profile_line {
    float cy[RIDGE_PROFILE_CPS], cz[RIDGE_PROFILE_CPS];
    float py[PROFILE_SPANS][SPLINE_ORDER], pz[PROFILE_SPANS][SPLINE_ORDER], pw[PROFILE_SPANS][SPLINE_ORDER];
    bool rational;
    float t[RIDGE_PROFILE_SAMPLES_MAX];
    float cum[RIDGE_PROFILE_SAMPLES_MAX];
    int exact;
} profile_line;

static void bezier_to_power(const float b[SPLINE_ORDER], float a[SPLINE_ORDER]) {
    a[0] = b[0];
    a[1] = 3.0f * (b[1] - b[0]);
    a[2] = 3.0f * (b[2] - 2.0f * b[1] + b[0]);
    a[3] = b[3] - 3.0f * b[2] + 3.0f * b[1] - b[0];
}

static void profile_line_init(profile_line *pl, const ridge_shape *s) {
    ridge_profile_controls_full(s->h, s->w, s->a, s->s, pl->cy, pl->cz);
    float cw[RIDGE_PROFILE_CPS], wy[RIDGE_PROFILE_CPS], wz[RIDGE_PROFILE_CPS];
    pl->rational = ridge_profile_weights(s->s, cw);
    if (pl->rational)
        for (uint32_t i = 0u; i < RIDGE_PROFILE_CPS; i++) wy[i] = cw[i] * pl->cy[i], wz[i] = cw[i] * pl->cz[i];
    for (uint32_t k = 0u; k < PROFILE_SPANS; k++) {
        float b[SPLINE_ORDER];
        spline_span_bezier(pl->rational ? wy : pl->cy, RIDGE_PROFILE_CPS, k, b);
        bezier_to_power(b, pl->py[k]);
        spline_span_bezier(pl->rational ? wz : pl->cz, RIDGE_PROFILE_CPS, k, b);
        bezier_to_power(b, pl->pz[k]);
        if (!pl->rational) continue;
        spline_span_bezier(cw, RIDGE_PROFILE_CPS, k, b);
        bezier_to_power(b, pl->pw[k]);
    }
}

// Curve point and d/dt at t in [0, 1].
static void profile_point(const profile_line *pl, float t, float *y, float *z, float *dy, float *dz) {
    float u = fm_clampf(t, 0.0f, 1.0f) * (float)PROFILE_SPANS;
    uint32_t k = (uint32_t)u;
    if (k >= PROFILE_SPANS) k = PROFILE_SPANS - 1u;
    u -= (float)k;
    const float *a = pl->py[k], *b = pl->pz[k];
    *y = ((a[3] * u + a[2]) * u + a[1]) * u + a[0];
    *z = ((b[3] * u + b[2]) * u + b[1]) * u + b[0];
    *dy = ((3.0f * a[3] * u + 2.0f * a[2]) * u + a[1]) * (float)PROFILE_SPANS;
    *dz = ((3.0f * b[3] * u + 2.0f * b[2]) * u + b[1]) * (float)PROFILE_SPANS;
    if (pl->rational) { // (W c)' = W' c + W c': c = (W c) / W, c' = ((W c)' - W' c) / W
        const float *c = pl->pw[k];
        float wd = ((c[3] * u + c[2]) * u + c[1]) * u + c[0];
        float dw = ((3.0f * c[3] * u + 2.0f * c[2]) * u + c[1]) * (float)PROFILE_SPANS;
        *y /= wd, *z /= wd;
        *dy = (*dy - dw * *y) / wd;
        *dz = (*dz - dw * *z) / wd;
    }
}

// Dense undilated polyline at equal arclength (RIDGE_PROFILE_SAMPLES_MAX vertices), placed from a
// fine arclength table held in `fine` (PROFILE_FINE + 1 floats). The table integrates the curve's
// speed (Simpson on pairs of steps, O(h^4)), not chords, so prof_len is the curve's true length to
// ~1e-7 and the vertices' cum[] are their arclengths, not the shorter chord sums.
static void profile_polyline(profile_line *pl, ridge_template *t, float *fine) {
    float y, z, dy, dz, sp[3];
    const float dt = 1.0f / (float)PROFILE_FINE;
    fine[0] = 0.0f;
    profile_point(pl, 0.0f, &y, &z, &dy, &dz);
    sp[0] = fm_sqrtf(dy * dy + dz * dz);
    for (uint32_t i = 0u; i + 2u <= PROFILE_FINE; i += 2u) {
        profile_point(pl, (float)(i + 1u) * dt, &y, &z, &dy, &dz);
        sp[1] = fm_sqrtf(dy * dy + dz * dz);
        profile_point(pl, (float)(i + 2u) * dt, &y, &z, &dy, &dz);
        sp[2] = fm_sqrtf(dy * dy + dz * dz);
        // First half of the panel by the 3-point rule (5, 8, -1) / 12, the whole by Simpson.
        fine[i + 1u] = fine[i] + dt * (5.0f * sp[0] + 8.0f * sp[1] - sp[2]) / 12.0f;
        fine[i + 2u] = fine[i] + dt * (sp[0] + 4.0f * sp[1] + sp[2]) / 3.0f;
        sp[0] = sp[2];
    }
    const uint32_t n = RIDGE_PROFILE_SAMPLES_MAX;
    const float total = fine[PROFILE_FINE];
    CORE_ASSERT(fm_isfinite(total)); // shape_check bounds every length by CORE_LENGTH_MAX
    uint32_t i = 0u;
    for (uint32_t j = 0u; j < n; j++) {
        float target = total * (float)j / (float)(n - 1u);
        while (i + 1u < PROFILE_FINE && fine[i + 1u] < target) i++; // total steps bounded by PROFILE_FINE
        float d = fine[i + 1u] - fine[i];
        float f = d > 0.0f ? fm_clampf((target - fine[i]) / d, 0.0f, 1.0f) : 0.0f;
        float tt = j + 1u == n ? 1.0f : ((float)i + f) / (float)PROFILE_FINE;
        pl->t[j] = tt;
        pl->cum[j] = target;
        profile_point(pl, tt, &t->prof_y[j], &t->prof_z[j], &dy, &dz);
    }
    // The clamped curve ends exactly on the end control points; the power form only to rounding.
    t->prof_y[0] = pl->cy[0];
    t->prof_z[0] = pl->cz[0];
    t->prof_y[n - 1u] = pl->cy[RIDGE_PROFILE_CPS - 1u];
    t->prof_z[n - 1u] = pl->cz[RIDGE_PROFILE_CPS - 1u];
    t->prof_n = n;
}

static void profile_cumulate(profile_line *pl, const ridge_template *t) {
    pl->cum[0] = 0.0f;
    for (uint32_t j = 1u; j < t->prof_n; j++) {
        float ey = t->prof_y[j] - t->prof_y[j - 1u], ez = t->prof_z[j] - t->prof_z[j - 1u];
        pl->cum[j] = pl->cum[j - 1u] + fm_sqrtf(ey * ey + ez * ez);
    }
}

// Profile point and unit tangent at arclength sigma along the polyline (on the B-spline when exact).
static void profile_at(const profile_line *pl, const ridge_template *t, float sigma, float *y, float *z,
                       float *ty, float *tz) {
    uint32_t lo = 0u, hi = t->prof_n - 1u;
    while (hi - lo > 1u) { // bisection: log2(RIDGE_PROFILE_SAMPLES_MAX) passes
        uint32_t mid = (lo + hi) / 2u;
        if (pl->cum[mid] <= sigma) lo = mid;
        else hi = mid;
    }
    float d = pl->cum[lo + 1u] - pl->cum[lo];
    float f = d > 0.0f ? fm_clampf((sigma - pl->cum[lo]) / d, 0.0f, 1.0f) : 0.0f;
    float ey, ez;
    if (pl->exact) {
        profile_point(pl, pl->t[lo] + f * (pl->t[lo + 1u] - pl->t[lo]), y, z, &ey, &ez);
    } else {
        ey = t->prof_y[lo + 1u] - t->prof_y[lo];
        ez = t->prof_z[lo + 1u] - t->prof_z[lo];
        *y = t->prof_y[lo] + f * ey;
        *z = t->prof_z[lo] + f * ez;
    }
    float l = fm_sqrtf(ey * ey + ez * ez);
    if (l > 0.0f) {
        *ty = ey / l;
        *tz = ez / l;
    } else {
        *ty = 1.0f;
        *tz = 0.0f;
    }
}

bool ridge_cross_slope_ok(float k, float a) { return fm_absf(k) * 0.5f * a <= RIDGE_CROSS_SLOPE_MAX; }

static core_err shape_check(const ridge_shape *s) {
    const float *v[3] = {s->c1, s->c2, s->c3};
    if (!fm_isfinite(s->h) || !fm_isfinite(s->w) || !fm_isfinite(s->a) || !fm_isfinite(s->tip_r))
        return CORE_ERR_NAN;
    for (uint32_t k = 0u; k < 3u; k++)
        for (uint32_t c = 0u; c < 3u; c++)
            if (!fm_isfinite(v[k][c])) return CORE_ERR_NAN;
    if (!fm_isfinite(s->s) || !fm_isfinite(s->k)) return CORE_ERR_NAN;
    // Finite but beyond CORE_LENGTH_MAX: the profile's squared speeds could overflow to inf (then NaN).
    if (fm_absf(s->h) > CORE_LENGTH_MAX || s->w > CORE_LENGTH_MAX || s->a > CORE_LENGTH_MAX ||
        s->tip_r > CORE_LENGTH_MAX)
        return CORE_ERR_ARG;
    for (uint32_t k = 0u; k < 3u; k++)
        for (uint32_t c = 0u; c < 3u; c++)
            if (fm_absf(v[k][c]) > CORE_LENGTH_MAX) return CORE_ERR_ARG;
    if (!(s->s >= RIDGE_S_MIN && s->s <= RIDGE_S_MAX)) return CORE_ERR_ARG;
    if (!(s->w > 0.0f) || !(s->a >= ridge_a_over_w_min(s->s) * s->w) || s->tip_r < 0.0f) return CORE_ERR_ARG;
    if (!ridge_cross_slope_ok(s->k, s->a)) return CORE_ERR_ARG;
    if (s->probe != RIDGE_PROBE_SURFACE && s->probe != RIDGE_PROBE_CENTRES && s->probe != RIDGE_PROBE_VERTICAL)
        return CORE_ERR_ARG;
    return CORE_OK;
}

// Points in row k of `rows` over m: rows differ by at most one point, spread evenly.
static uint32_t row_start(uint32_t k, uint32_t m, uint32_t rows) { return k * m / rows; }

// Whether prof holds the (dilated) profile polyline of s's cross-section.
static int profile_reusable(const ridge_shape *s, const ridge_template *prof) {
    if (!prof || s->probe == RIDGE_PROBE_SURFACE || !(s->tip_r > 0.0f)) return 0;
    if (prof->prof_n < 2u || prof->prof_n > RIDGE_PROFILE_SAMPLES_MAX) return 0;
    return prof->prof_probe == s->probe && prof->prof_key[0] == s->h && prof->prof_key[1] == s->w &&
           prof->prof_key[2] == s->a && prof->prof_key[3] == s->tip_r && prof->prof_key[4] == s->s;
}

core_err ridge_sample(const ridge_shape *s, uint32_t m, ridge_template *t) {
    return ridge_sample_with_profile(s, m, NULL, t);
}

core_err ridge_sample_with_profile(const ridge_shape *s, uint32_t m, const ridge_template *prof, ridge_template *t) {
    if (!s || !t || m == 0u) return CORE_ERR_ARG;
    core_err e = shape_check(s);
    if (e != CORE_OK) return e;
    if (m > TEMPLATE_POINTS_MAX) return CORE_ERR_CAPACITY;
    traj tr;
    e = traj_build(s, &tr);
    if (e != CORE_OK) return e;

    profile_line pl;
    const int reuse = profile_reusable(s, prof);
    // t's own key stays only when its profile is the one reused; else it is void until this succeeds
    // (tip_r -1 matches no shape).
    if (!(reuse && prof == t)) t->prof_key[3] = -1.0f;
    if (reuse) {
        // The envelope polyline of the same cross-section: copied (nothing to do when prof is t).
        if (prof != t) {
            for (uint32_t j = 0u; j < prof->prof_n; j++) {
                t->prof_y[j] = prof->prof_y[j];
                t->prof_z[j] = prof->prof_z[j];
            }
            t->prof_n = prof->prof_n;
        }
        pl.exact = 0;
    } else {
        profile_line_init(&pl, s);
        profile_polyline(&pl, t, t->weight);
        pl.exact = 1;
    }
    if (!reuse && s->probe != RIDGE_PROBE_SURFACE && s->tip_r > 0.0f) {
        // The envelope goes through the x/y scratch (free until the samples are written) then back.
        uint32_t n_env = 0u;
        e = ridge_profile_dilate(t->prof_y, t->prof_z, t->prof_n, s->tip_r, s->probe == RIDGE_PROBE_VERTICAL,
                                 t->x, t->y, RIDGE_PROFILE_SAMPLES_MAX, &n_env);
        if (e != CORE_OK) return e;
        for (uint32_t j = 0u; j < n_env; j++) {
            t->prof_y[j] = t->x[j];
            t->prof_z[j] = t->y[j];
        }
        t->prof_n = n_env;
        pl.exact = 0;
    }
    if (!pl.exact) profile_cumulate(&pl, t); // the envelope polyline is the surface: chord lengths
    const float prof_len = pl.cum[t->prof_n - 1u], traj_len = tr.cum[TRAJ_STEPS];
    if (!(prof_len > 0.0f) || !(traj_len > 0.0f)) return CORE_ERR_DEGENERATE;

    // Rows so that cells are about square: rows / across = traj_len / prof_len, rows * across = m.
    float rows_f = fm_sqrtf((float)m * traj_len / prof_len) + 0.5f;
    uint32_t rows = rows_f < 1.0f ? 1u : (rows_f > (float)m ? m : (uint32_t)rows_f);

    // Pass 1: profile point and tangent of each sample into (x, y, z, weight). Rows of the same size
    // share them, so only the first row of each size evaluates the curve; the rest copy it.
    uint32_t first_of_size[2] = {UINT32_MAX, UINT32_MAX};
    const uint32_t small = m / rows;
    for (uint32_t k = 0u; k < rows; k++) {
        uint32_t o = row_start(k, m, rows), nk = row_start(k + 1u, m, rows) - o;
        uint32_t which = nk == small ? 0u : 1u;
        if (first_of_size[which] != UINT32_MAX) {
            uint32_t src = first_of_size[which];
            for (uint32_t i = 0u; i < nk; i++) {
                t->x[o + i] = t->x[src + i];
                t->y[o + i] = t->y[src + i];
                t->z[o + i] = t->z[src + i];
                t->weight[o + i] = t->weight[src + i];
            }
            continue;
        }
        first_of_size[which] = o;
        for (uint32_t i = 0u; i < nk; i++) {
            float sigma = prof_len * ((float)i + 0.5f) / (float)nk;
            profile_at(&pl, t, sigma, &t->x[o + i], &t->y[o + i], &t->z[o + i], &t->weight[o + i]);
        }
    }
    // Pass 2: each row's frame at the middle of its arclength extent, then the points in place.
    // A row of nk points spans traj_len * nk / m, so every cell covers prof_len * traj_len / m.
    // The cross-curvature raises each point by k y^2 / 2 (its tangent by k y ty): the samples keep
    // their places along the flat profile's arclength, and the weight, |S_u x S_v| with S_u the
    // raised profile's derivative along that arclength, is the curved surface's own area.
    const float cell = prof_len * traj_len / (float)m, kc = s->k;
    float area = 0.0f;
    for (uint32_t k = 0u; k < rows; k++) {
        uint32_t o = row_start(k, m, rows), o1 = row_start(k + 1u, m, rows);
        float sigma = traj_len * 0.5f * (float)(o + o1) / (float)m;
        row_frame fr;
        traj_frame(&tr, traj_param_at(&tr, sigma), &fr);
        const float inv_speed = 1.0f / fm_sqrtf(vec3_dot(fr.dC, fr.dC));
        float row_area = 0.0f; // summed per row, then rows: keeps the float total to ~1e-6
        for (uint32_t i = o; i < o1; i++) {
            float y = t->x[i], z = t->y[i] + 0.5f * kc * y * y, ty = t->z[i], tz = t->weight[i] + kc * y * ty;
            float P[3], Su[3], Sv[3];
            for (uint32_t c = 0u; c < 3u; c++) {
                P[c] = fr.C[c] + y * fr.B[c] + z * fr.N[c];
                Su[c] = ty * fr.B[c] + tz * fr.N[c];
                Sv[c] = (fr.dC[c] + y * fr.dB[c] + z * fr.dN[c]) * inv_speed;
            }
            float X[3] = {Su[1] * Sv[2] - Su[2] * Sv[1], Su[2] * Sv[0] - Su[0] * Sv[2], Su[0] * Sv[1] - Su[1] * Sv[0]};
            float wgt = fm_sqrtf(vec3_dot(X, X)) * cell;
            t->x[i] = P[0];
            t->y[i] = P[1];
            t->z[i] = P[2];
            t->weight[i] = wgt;
            row_area += wgt;
        }
        area += row_area;
    }
    t->m = m;
    t->area = area;
    t->prof_len = prof_len;
    t->traj_len = traj_len;
    t->rows = rows;
    t->prof_key[0] = s->h, t->prof_key[1] = s->w, t->prof_key[2] = s->a, t->prof_key[3] = s->tip_r, t->prof_key[4] = s->s;
    t->prof_probe = s->probe;
    return CORE_OK;
}
