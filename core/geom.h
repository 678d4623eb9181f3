// Rigid motions for the template pose: rotation from three angles, applying R and t to point arrays,
// and the symmetric 3x3 eigen-decomposition the automatic initialisation needs (PCA of a region).
#ifndef CORE_GEOM_H
#define CORE_GEOM_H

#include <stdint.h> // uint32_t
#include "err.h"    // core_err

// A pose: local template frame -> scan frame, p_scan = R * p_local + t.
typedef struct pose {
    float R[9]; // row-major
    float t[3];
} pose;

// R = Rz(rz) * Ry(ry) * Rx(rx), angles in radians (the fit's rotation parameters).
void geom_rotation_xyz(float rx, float ry, float rz, float R[9]);
// C = A * B for row-major 3x3.
void geom_mat3_mul(const float A[9], const float B[9], float C[9]);
// Applies pose to n points: out = R * in + t. In and out may alias.
void geom_apply(const pose *p, const float *x, const float *y, const float *z, uint32_t n,
                float *ox, float *oy, float *oz);
// Inverse of the pose applied to one point: local = R^T (q - t).
void geom_apply_inverse_point(const pose *p, const float q[3], float out[3]);
// Eigen-decomposition of a symmetric 3x3 (Jacobi, bounded sweeps): values ascending, vectors as
// columns of V (row-major), right-handed.
// @retval CORE_OK / CORE_ERR_NAN
core_err geom_eigen_sym3(const float A[9], float values[3], float V[9]);

#endif
