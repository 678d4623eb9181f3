// Private to core/fit/: the binned height profile across a direction and the angle scan over it
// (fit_init.c and init_candidates.c call it).
#ifndef CORE_FIT_INIT_SCAN_H
#define CORE_FIT_INIT_SCAN_H

#include <stdint.h>          // uint32_t
#include "../fit_internal.h" // fit_state

// Where the profile is taken: profile_geom (core/fit_state.h, the initialisation keeps it between steps).

// Points a 3-bin window needs before its mean counts as evidence (sparse bins of a crowded scan's
// thin end, or an outlier alone in its bin, must not make a ridge).
#define FIT_WINDOW_POINTS_MIN 4.0f

// Sets the direction of g to deg degrees from plane_u.
void scan_set_angle(profile_geom *g, float deg);
// Across coordinate of subset point j for the direction of g.
float scan_across(const fit_state *st, const profile_geom *g, uint32_t j);
// Along coordinate of subset point j for the direction of g.
float scan_along(const fit_state *st, const profile_geom *g, uint32_t j);
// Bins every stride-th subset point's sub_h across g into prof_sum / prof_cnt (trimmed: the extreme
// on each side dropped once a bin holds 5 points) and prof_mean (smoothed means, empty bins filled
// from a neighbour), wx as scratch. Returns the filled bin count.
uint32_t scan_profile_bin(fit_state *st, const profile_geom *g, uint32_t stride);
// Median of the filled bins' trimmed means; 0 when none is filled.
float scan_profile_median(fit_state *st, uint32_t nb);
// The profile's most significant extreme: its signed prominence over the median, its bin in *kb and
// its score (window mean's distance from the median times sqrt(window points)) in *score.
float scan_profile_best(fit_state *st, uint32_t nb, uint32_t *kb, float *score);
// Full width at half prominence around bin kb (scan units); the sub-bin offset of the peak in *shift.
float scan_profile_fwhm(const fit_state *st, const profile_geom *g, uint32_t kb, float base, float prom,
                        float *shift);
// Robust sigma (1.4826 MAD) of the heights about the profile's local line (their bin's trimmed mean,
// sloped as its neighbours'), over the bins of the current profile holding at least
// FIT_NOISE_BIN_POINTS_MIN points with neighbours that do (wx as scratch): the scanner's noise measured
// locally, so neither the base's shape nor other ridges nor the flanks inflate it. 0 when fewer than
// 16 points qualify.
#define FIT_NOISE_BIN_POINTS_MIN 3.0f
float scan_local_noise(fit_state *st, const profile_geom *g);
// Scans angles lo..hi in steps of d degrees (at most FIT_ANGLE_STEPS_MAX); the best angle in *best_deg.
// Returns the best |score|, or -1 when no angle had 3 filled bins.
#define FIT_ANGLE_STEPS_MAX 1024u
float scan_angles(fit_state *st, profile_geom *g, float lo, float hi, float d, uint32_t stride, float *best_deg);
// The same scan in parts, so it can run a few angles per fit_step: the angle count of lo..hi in steps
// of d (at most FIT_ANGLE_STEPS_MAX), and angles from..to-1 of it (angle s at lo + d s, as scan_angles
// takes them) given the best |score| so far (-1: none); returns the best after them, *best_deg its angle.
uint32_t scan_angle_count(float lo, float hi, float d);
float scan_angles_part(fit_state *st, profile_geom *g, float lo, float d, uint32_t from, uint32_t to, uint32_t stride,
                       float best, float *best_deg);

#endif
