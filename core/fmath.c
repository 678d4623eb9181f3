// Float-only trigonometry and exponential by range reduction and short minimax-style polynomials:
// the core must link without libm on the target, and the fit needs only a few ulp.
#include "fmath.h" // fm_sinf, fm_cosf, fm_atan2f, fm_acosf, fm_expf

// sin on [-pi/4, pi/4]
static float sin_kernel(float x) {
    float x2 = x * x;
    return x * (1.0f + x2 * (-1.6666667e-1f + x2 * (8.3333338e-3f + x2 * (-1.9840874e-4f + x2 * 2.7525562e-6f))));
}
// cos on [-pi/4, pi/4]
static float cos_kernel(float x) {
    float x2 = x * x;
    return 1.0f + x2 * (-0.5f + x2 * (4.1666668e-2f + x2 * (-1.3888889e-3f + x2 * (2.4801587e-5f - x2 * 2.7557314e-7f))));
}

// Reduces x to r in [-pi/4, pi/4] with x = r + q*pi/2; the split constant keeps the error small
// for the angles the fit uses (|x| up to a few thousand radians).
static float reduce_quadrant(float x, int *q) {
    const float two_over_pi = 0.63661977f;
    const float pio2_hi = 1.5707963705062866f;
    const float pio2_lo = -4.3711388e-8f;
    float k = x * two_over_pi;
    k = k >= 0.0f ? (float)(int)(k + 0.5f) : -(float)(int)(-k + 0.5f);
    *q = (int)k;
    return (x - k * pio2_hi) - k * pio2_lo;
}

float fm_sinf(float x) {
    int q;
    float r = reduce_quadrant(x, &q);
    switch (q & 3) {
    case 0: return sin_kernel(r);
    case 1: return cos_kernel(r);
    case 2: return -sin_kernel(r);
    default: return -cos_kernel(r);
    }
}

float fm_cosf(float x) {
    int q;
    float r = reduce_quadrant(x, &q);
    switch (q & 3) {
    case 0: return cos_kernel(r);
    case 1: return -sin_kernel(r);
    case 2: return -cos_kernel(r);
    default: return sin_kernel(r);
    }
}

// atan on [0, 1] via atan(x) = pi/4 + atan((x-1)/(x+1)) for x > tan(pi/8), series otherwise.
static float atan_unit(float x) {
    float off = 0.0f;
    if (x > 0.41421356f) {
        x = (x - 1.0f) / (x + 1.0f);
        off = FM_PI / 4.0f;
    }
    float x2 = x * x;
    float p = x * (1.0f + x2 * (-3.3333331e-1f + x2 * (1.9999682e-1f + x2 * (-1.4270076e-1f + x2 * (1.0878953e-1f - x2 * 7.3489621e-2f)))));
    return off + p;
}

float fm_atan2f(float y, float x) {
    float ax = fm_absf(x), ay = fm_absf(y);
    if (ax == 0.0f && ay == 0.0f) return 0.0f;
    float a = ay <= ax ? atan_unit(ay / ax) : FM_PI / 2.0f - atan_unit(ax / ay);
    if (x < 0.0f) a = FM_PI - a;
    return y < 0.0f ? -a : a;
}

float fm_acosf(float x) {
    x = fm_clampf(x, -1.0f, 1.0f);
    return fm_atan2f(fm_sqrtf((1.0f - x) * (1.0f + x)), x);
}

float fm_expf(float x) {
    x = fm_clampf(x, -87.0f, 88.0f);
    // e^x = 2^k * e^r, |r| <= ln2/2
    const float ln2 = 0.69314718f;
    float kf = x / ln2;
    int k = (int)(kf >= 0.0f ? kf + 0.5f : kf - 0.5f);
    float r = x - (float)k * ln2;
    float p = 1.0f + r * (1.0f + r * (0.5f + r * (1.6666667e-1f + r * (4.1666668e-2f + r * (8.3333338e-3f + r * 1.3888889e-3f)))));
    // scale by 2^k with a bounded loop (|k| <= 127)
    float s = k >= 0 ? 2.0f : 0.5f;
    int n = k >= 0 ? k : -k;
    for (int i = 0; i < n && i < 128; i++) p *= s;
    return p;
}
