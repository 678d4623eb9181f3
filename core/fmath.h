// Single-precision maths the core needs, written here so the core links against nothing but libgcc
// (no libm on the target). Accuracy: a few ulp over the documented ranges.
#ifndef CORE_FMATH_H
#define CORE_FMATH_H

#include <stdbool.h> // bool

// True for every value except NaN and +-infinity (no <math.h>: freestanding).
static inline bool fm_isfinite(float x) { return (x - x) == 0.0f; }
static inline float fm_absf(float x) { return x < 0.0f ? -x : x; }
static inline float fm_minf(float a, float b) { return a < b ? a : b; }
static inline float fm_maxf(float a, float b) { return a > b ? a : b; }
static inline float fm_clampf(float x, float lo, float hi) { return x < lo ? lo : (x > hi ? hi : x); }
// Square root; the build uses -fno-math-errno so this is one instruction (vsqrt.f32, sqrtss).
static inline float fm_sqrtf(float x) { return __builtin_sqrtf(x); }

#define FM_PI 3.14159265358979f

float fm_sinf(float x);            // any finite x
float fm_cosf(float x);            // any finite x
float fm_atan2f(float y, float x); // (-pi, pi]; 0 for (0, 0)
float fm_acosf(float x);           // x clamped to [-1, 1]
float fm_expf(float x);            // x in [-87, 88]

#endif
