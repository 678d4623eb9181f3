// The uncertainty of the measured h and w (private to the fit; see fit_cov.c for the method).
#ifndef CORE_FIT_COV_H
#define CORE_FIT_COV_H

#include <stdbool.h> // bool
#include "fit.h"     // fit_state, FIT_PARAMS_MAX

typedef struct fit_uncertainty {
    bool determined;         // h's uncertainty follows from the data (false: see fit_uncertainty_of)
    float h_sigma, w_sigma;  // standard uncertainties of the measured h, w
    float h_U95, w_U95;      // expanded (95 %, k from the effective degrees of freedom)
    float dof;               // effective degrees of freedom of the residual variance
    float k;                 // coverage factor used
    float n_eff_ratio;       // effective / actual residual count (neighbour correlation), in (0, 1]
} fit_uncertainty;

// The uncertainty of the measured (hm, wm) = ridge_measure of T(v) from the footprint's least squares
// at its optimum v (pose moves 0, the fitted intrinsic values): the covariance over the free
// parameters the last stage moved (with their correlations), the residual sandwich (J^T J)^-1 (sum
// r_i^2 J_i J_i^T) (J^T J)^-1 (s^2 (J^T J)^-1 when it has too few residuals), over the effective point
// count, propagated through the gradient of the measure; the residuals are the fit's (weighted by the
// noise's shape, estimated again at v: fit_footprint_noise_shape, which leaves st->ls_eps set). One
// noise-shape pass, one normal-equation pass (counted as an evaluation), one residual pass and the
// sandwich's pass (fit_footprint_noise_rows). Undetermined (no more residuals than free
// parameters, all of them zero, or h or w not fixed by the data, e.g. locked): that one reports sigma
// = |hm| (|wm|) and U95 = 2 sigma; correlated residuals only lower dof (raise k), however far;
// determined says whether h's came from the data.
// @retval CORE_OK (out filled)
// @retval an error of the normal-equation pass
core_err fit_uncertainty_of(fit_state *st, const float v[FIT_PARAMS_MAX], float hm, float wm, fit_uncertainty *out);

// Student's t quantile t(0.975; dof) for dof >= 1 (two-sided 95 %): a table below 10 degrees (at the
// integer below dof, so never smaller than the exact value), the Cornish-Fisher series above (within
// 2e-4 of the exact value). dof < 1 gives t(0.975; 1).
float fit_student_t95(float dof);

#endif
