// Private to core/fit/: the candidate ridges of the binned profile (fit_init.c calls it).
#ifndef CORE_FIT_INIT_CANDIDATES_H
#define CORE_FIT_INIT_CANDIDATES_H

#include "init_scan.h" // profile_geom, fit_state

// Detection: an extreme's window mean must stand FIT_SE_K standard errors of a binned mean
// (sigma / sqrt(points)) out of the profile's median, and at least FIT_POINT_K per-point sigmas.
#define FIT_SE_K 6.0f
#define FIT_POINT_K 1.0f
// Candidates kept beside the most prominent one: at least this fraction of its prominence.
#define FIT_CAND_REL_MIN 0.3f

// Fills st->cand with the profile's significant local extremes (profile for g current, median med,
// noise sigma), each with offset, prominence h0, FWHM w0, along-extent, template width a, the base
// quadric's tangent plane under it and its score (prominence in standard errors); extremes on one
// feature (closer than their mean width) merged into the most significant, the edges of a step (its
// two sides at levels differing by more than half the extreme) left out and counted in st->steps;
// most significant first.
// Returns st->cand_n.
uint32_t cand_collect(fit_state *st, const profile_geom *g, float med, float sigma);
// True when candidate i has at least FIT_CAND_REL_MIN of the largest prominence of all candidates (of
// either polarity): a feature, not a noise extreme or the base's leftover.
bool cand_is_feature(const fit_state *st, uint32_t i);
// Tags the candidates 0..cand_n-1 (cand_tag) and each subset point with the candidate whose band it
// lies in (sub_owner: the nearest axis across, within FIT_OWN_W of its width, of the features among
// them (cand_is_feature); -1: the base), so the run of one candidate leaves
// the others' points out of its footprint. cand_across must be current.
#define FIT_OWN_W 1.0f
void cand_tag_owners(fit_state *st, const profile_geom *g);
// The template's total width a of each candidate reaches no further than the nearest other feature's
// band (cand_is_feature, FIT_OWN_W of its width about its axis), and no less than FIT_A_OVER_W0_MIN of
// its own width: a template whose flat wings lie over a neighbouring ridge stands where the scan is
// not (the neighbour's top above it), and its M (the template-to-scan mean) counts that as misfit.
// Seed 11's multi/1 (flat-topped ridges 1.7 w apart, a = 4 w) was measured right with M 1.01 times
// the plausibility limit; 0.63 now (AUTO's start floors a at 3 w). At seeds 2026, 7, 11 no corpus
// verdict moves; the multi cases' M falls by up to 56 %, their h and w move by 0.6 % at most.
// cand_across must be current.
#define FIT_A_OVER_W0_MIN 2.6f
void cand_room_to_neighbours(fit_state *st);
// Keeps the candidates of the feature inspected, each with its normal out of the part: RIDGE those
// standing up from +z (or, when no feature among them (cand_is_feature, and a score of at least
// FIT_CAND_REL_MIN of the most significant one's) does, the scan read from the other side: a part
// turned over, whose noise may still show a ridge of a hundredth of the groove, and a laser's outliers
// a sliver as high as two thirds of it),
// GROOVE the mirror, ANY all as seen from +z; then only those with at least FIT_CAND_REL_MIN of the
// first (most significant) one's prominence. Returns the count left.
uint32_t cand_select_feature(fit_state *st, fit_feature f);

#endif
