// The no-ridge decision of the final measures (fit_result.c calls it): a pure function of what the
// fit measured, so each refusal is tested on its own and every reason is one static sentence a user
// can act on.
#ifndef CORE_FIT_FIT_NO_RIDGE_H
#define CORE_FIT_FIT_NO_RIDGE_H

#include <stdbool.h> // bool
#include "../fit.h"  // fit_evidence, fit_feature

// A feature wider than this fraction of the scan's extent is the base's own shape (a tight crop, the
// base 2.5 w across, puts a ridge at 0.4; its fitted width may come out a little wider).
#define FIT_WIDE_MAX 0.6f

// What the decision looks at, all in scan units.
typedef struct no_ridge_in {
    fit_evidence ev;        // the footprint's evidence (fit_footprint_evidence)
    bool measured;          // ridge_measure found a crest on the fitted profile
    float h, w;             // measured (contract meaning)
    float h_sigma, w_sigma; // their uncertainties
    bool h_determined;      // h_sigma came from a positive curvature (else it is |h|)
    float rms_fp;           // rms of the footprint's point-to-surface residuals
    float M;                // mean template-to-scan distance over all the template's points (as reported)
    float M_trim;           // the same over the best 90 % of them
    float M_occluded;       // the same without one flank's points (fit_m_without_flank): an occluded wall
    float noise, spacing;   // the scan's noise sigma and point spacing
    float extent, zspan;    // the scan's in-plane extent and height span
    fit_feature feature;    // the feature inspected
    bool automatic;         // AUTO found the feature itself: implausible results are refused too (M far
                            // above the noise, an undetermined h or w); the paper's strategies and D
                            // report what they reached
} no_ridge_in;


// True when a feature of height h is taller than the scan's height span zspan allows (1.5 times it
// plus a spacing: the base itself, or a template standing on a wrong normal), the "as tall as the
// scan" refusal. fit.c asks it of a start too: such a start is not fitted (see there).
bool fit_as_tall_as_scan(float h, float zspan, float spacing);

// NULL when the fit is a ridge (or groove) to report; else why not (lower case, no full stop).
const char *fit_no_ridge_reason(const no_ridge_in *in);

#endif
