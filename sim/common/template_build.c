// Rebuilding the reported template (see template_build.h). The shape mapping is the one the fit uses
// (core/fit_cost.c, fit_shape_of): a straight ridge of h, w, a, len with fullness s, its trajectory
// ends at -len/2 and +len/2 along the axis, offset by c1 and c3 across and along the normal, over a
// base of cross-curvature k.
#include <stdio.h>                     // snprintf
#include "core/config.h"               // TEMPLATE_POINTS_MAX
#include "core/geom.h"                 // geom_apply, pose
#include "sim/common/template_build.h" // template_build

void template_across(const float x[3], const float z[3], float y[3]) {
    y[0] = z[1] * x[2] - z[2] * x[1];
    y[1] = z[2] * x[0] - z[0] * x[2];
    y[2] = z[0] * x[1] - z[1] * x[0];
}

static void shape_of(const report_params *p, ridge_probe probe, float tip_r, ridge_shape *s) {
    const float len = (float)p->len;
    ridge_shape_straight(s, (float)p->h, (float)p->w, (float)p->a, len);
    s->s = (float)p->s;
    s->c1[0] = -0.5f * len, s->c1[1] = (float)p->c1[0], s->c1[2] = (float)p->c1[1];
    s->c2[0] = 0.0f, s->c2[1] = 0.0f, s->c2[2] = 0.0f;
    s->c3[0] = 0.5f * len, s->c3[1] = (float)p->c3[0], s->c3[2] = (float)p->c3[1];
    s->k = (float)p->k;
    s->probe = probe;
    s->tip_r = tip_r;
}

int template_build(const report_params *p, ridge_probe probe, float tip_r, uint32_t m, ridge_template *t,
                   double *xyz, char *err, size_t err_size) {
    if (m == 0) m = p->m;
    if (m == 0 || m > TEMPLATE_POINTS_MAX) {
        snprintf(err, err_size, "template points %u: want 1 to %u", m, (unsigned)TEMPLATE_POINTS_MAX);
        return -1;
    }
    ridge_shape s;
    shape_of(p, probe, tip_r, &s);
    core_err e = ridge_sample(&s, m, t);
    if (e != CORE_OK) {
        snprintf(err, err_size, "the template's parameters cannot be sampled: %s", core_err_str(e));
        return -1;
    }
    pose ps;
    float x[3], z[3], y[3];
    for (int k = 0; k < 3; k++) x[k] = (float)p->axis_dir[k], z[k] = (float)p->normal[k];
    template_across(x, z, y);
    for (int k = 0; k < 3; k++) {
        ps.R[3 * k] = x[k], ps.R[3 * k + 1] = y[k], ps.R[3 * k + 2] = z[k];
        ps.t[k] = (float)(p->axis_point[k] - p->frame_origin[k]);
    }
    geom_apply(&ps, t->x, t->y, t->z, t->m, t->x, t->y, t->z);
    for (uint32_t i = 0; i < t->m; i++) {
        xyz[3u * i] = p->frame_origin[0] + (double)t->x[i];
        xyz[3u * i + 1u] = p->frame_origin[1] + (double)t->y[i];
        xyz[3u * i + 2u] = p->frame_origin[2] + (double)t->z[i];
    }
    return 0;
}
