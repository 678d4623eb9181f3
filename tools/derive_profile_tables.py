#!/usr/bin/python3
"""Derive (and check) the ridge profile's fullness tables of core/ridge_profile.c.

Offline, once per change of the profile family: NOT part of the build or the tests; the product and
its tests need no Python. Needs Debian's python3-numpy and python3-scipy (/usr/bin/python3).

The family (core/ridge_profile.c): a clamped uniform cubic B-spline of 12 control points; y of the end
points +-a/2, five bump points per side at y = +-w * T[0..4] (outermost first) on the base (z = 0),
the shoulder at z = T[5] * h, the crest pair at the z that puts the curve's middle at exactly h. The
bead end (full) is rational (a NURBS): control points 3, 4, 5 (and their mirrors) carry weights
PROFILE_FULL_LN_W (natural logarithms), every other point 1; the plain B-spline bead end before it
(PROFILE_FULL_PLAIN, `derive full_plain`: the worst reading over bead_sets()) still ends
the family's paths outside a narrow window about s = 1.
A table T is judged as the fit judges it: a member of fixed T, free scale in h and w and base height,
fitted by least squares of the orthogonal distances to the exact target profile; its READING is the
height and the FWHM (ridge_measure) of that fitted member against the target's.

  check                 the readings of the tables now in core/ridge_profile.c (parsed from the file), on
                        the points the fit's least squares keeps and on every point
  derive default|long|full|full_plain|flat [--evals N] [--scratch]
                        Nelder-Mead on the table (start: the table in the file, or with --scratch the
                        rms-best table of a free least-squares fit); prints the table as C. full: the
                        table and weights of the least largest distance to the semicircle (SLSQP)
  mids                  the middle controls of the morph's paths (the straight lines' means)

Run from the repository's top folder: /usr/bin/python3 tools/derive_profile_tables.py check
"""
import re
import sys

import numpy as np
from scipy.interpolate import BSpline
from scipy.optimize import least_squares, minimize
from scipy.spatial import cKDTree

CPS = 12
KNOTS = np.r_[[0.0] * 4, np.arange(1, CPS - 3), [CPS - 3.0] * 4] / (CPS - 3.0)
SOURCE = 'core/ridge_profile.c'


def controls(tab, h=1.0, w=1.0, a=3.0, wts=None):
    """Control points (cy, cz) and weights cw; wts: the rational weights of points 3, 4, 5 (mirrored),
    None for the plain B-spline (every weight 1)."""
    y0, y1, y2, y3, y4, sh = tab
    cy = np.array([-a / 2, -y0, -y1, -y2, -y3, -y4, y4, y3, y2, y1, y0, a / 2]) * np.r_[1, [w] * 10, 1]
    w3, w4, w5 = (1.0, 1.0, 1.0) if wts is None else wts
    cw = np.array([1, 1, 1, w3, w4, w5, w5, w4, w3, 1, 1, 1.0])
    zs = sh * h
    # z(1/2) = (w4 z4 + 23 w5 z5 + 23 w6 z6 + w7 z7) / (w4 + 23 w5 + 23 w6 + w7) = h
    zc = (h * (2 * w4 + 46 * w5) - 2 * w4 * zs) / (46 * w5)
    return cy, np.array([0, 0, 0, 0, zs, zc, zc, zs, 0, 0, 0, 0]), cw


def curve(tab, h=1.0, w=1.0, a=3.0, n=6001, wts=None):
    cy, cz, cw = controls(tab, h, w, a, wts)
    t = np.linspace(0, 1, n)
    den = BSpline(KNOTS, cw, 3)(t)
    return BSpline(KNOTS, cw * cy, 3)(t) / den, BSpline(KNOTS, cw * cz, 3)(t) / den


def measure(tab, wts=None):
    """Height and FWHM of the member (h = w = 1), as ridge_measure reads them."""
    y, z = curve(tab, n=400001, wts=wts)
    i = int(np.argmax(z))
    h = z[i]
    half = h / 2
    r = np.where(z[i:] < half)[0][0] + i
    l = i - np.where(z[:i + 1][::-1] < half)[0][0]
    yr = np.interp(half, [z[r], z[r - 1]], [y[r], y[r - 1]])
    yl = np.interp(half, [z[l], z[l + 1]], [y[l], y[l + 1]])
    return h, yr - yl


def target(kind, y):
    """Exact profile, its height and FWHM (unit size)."""
    if kind == 'cosine':
        return np.where(abs(y) < 1, (1 + np.cos(np.pi * y)) / 2, 0.0), 1.0, 1.0
    if kind == 'gaussian':
        return np.exp(-4 * np.log(2) * y * y), 1.0, 1.0
    if kind == 'bead':  # semicircle of radius 1 on the base
        return np.sqrt(np.clip(1 - y * y, 0, None)), 1.0, np.sqrt(3)
    if kind.startswith('trap'):  # 'trap' or 'trapF': flank width F of the FWHM (default TRAP_FLANK)
        return trapezoid(y, float(kind[4:]) if len(kind) > 4 else TRAP_FLANK), 1.0, 1.0
    raise ValueError(kind)


# The full end's trapezoid (s = RIDGE_S_MAX): flat top, straight flanks each TRAP_FLANK of the FWHM wide
# (h / (w tan(flank angle)): 66 deg at h / w 0.45), fillets of 0.1 h at all four corners, as
# sim/synth/synth_profile.c's trap_eval draws the corpus's trapezoids (unit h and FWHM).
TRAP_FLANK, TRAP_FILLET = 0.2, 0.1


def trapezoid(y, flank):
    k = 1.0 / flank
    al = np.arctan(k)
    ca = np.cos(al)
    tl = TRAP_FILLET * np.tan(0.5 * al)
    xt, xb = 0.5 - 0.5 * flank, 0.5 + 0.5 * flank
    x = np.abs(np.asarray(y, float))
    rf = TRAP_FILLET
    z = np.zeros_like(x)
    top = x <= xt - tl
    z[top] = 1.0
    m = (x > xt - tl) & (x < xt + tl * ca)
    z[m] = 1.0 - rf + np.sqrt(np.maximum(0, rf * rf - (x[m] - (xt - tl)) ** 2))
    m = (x >= xt + tl * ca) & (x <= xb - tl * ca)
    z[m] = 1.0 - k * (x[m] - xt)
    m = (x > xb - tl * ca) & (x < xb + tl)
    z[m] = rf - np.sqrt(np.maximum(0, rf * rf - (x[m] - (xb + tl)) ** 2))
    return z


def signed_distance(y, z, ys, zs):
    """Orthogonal distance of each target point to the member's polyline (sign: above/below)."""
    c = np.c_[y, z]
    p = np.c_[ys, zs]
    _, j = cKDTree(c).query(p)
    best = np.full(len(p), np.inf)
    sign = np.ones(len(p))
    for k in (j - 1, j):
        k = np.clip(k, 0, len(c) - 2)
        a, b = c[k], c[k + 1]
        d = b - a
        ll = (d * d).sum(1)
        t = np.clip(((p - a) * d).sum(1) / np.where(ll > 0, ll, 1), 0, 1)
        e = p - (a + t[:, None] * d)
        dist = np.sqrt((e * e).sum(1))
        cross = d[:, 0] * (p - a)[:, 1] - d[:, 1] * (p - a)[:, 0]
        m = dist < best
        best[m] = dist[m]
        sign[m] = np.sign(cross[m])
    return best * np.where(sign == 0, 1, sign)


# The fit's least squares leaves out the foot band (core/fit_cost.c foot_band: FIT_FOOT_LO, FIT_FOOT_HI of
# h above the base, within FIT_ZONE_BASE w of the axis, core/fit_internal.h), where profile families
# differ most; a table is judged on the points the fit sees (with them all the cosine table read w
# +0.045 % in the fit, as the fit's own stop showed it: +0.04 .. +0.08 %).
FOOT_LO, FOOT_HI, ZONE_BASE = 0.04, 0.25, 1.1


def foot_cut(ys, zs, height, fwhm):
    keep = ~((zs > FOOT_LO * height) & (zs < FOOT_HI * height) & (abs(ys) < ZONE_BASE * fwhm))
    return ys[keep], zs[keep]


def reading(tab, kind, ys, zs, aspect=1.0, foot=True, wts=None):
    """(h error, FWHM error, rms) of the member of table tab (and rational weights wts) fitted to the
    points (ys, zs * aspect) the fit's least squares uses (the foot band left out; foot=False: every point)."""
    tab = np.asarray(tab, float)
    _, height, fwhm = target(kind, np.zeros(1))
    if foot:
        ys, zs = foot_cut(np.asarray(ys), np.asarray(zs), height, fwhm)

    def resid(p):
        y, z = curve(tab, p[0], p[1], a=6.0 * max(1.0, tab[0]), wts=wts)
        return signed_distance(y, z + p[2], ys, zs * aspect)

    r = least_squares(resid, np.array([aspect, 1.0, 0.0]), x_scale=0.01, diff_step=1e-6,
                      xtol=1e-12, ftol=1e-12, gtol=1e-12)
    hm, wm = measure(tab, wts)
    rms = np.sqrt(np.mean(r.fun ** 2)) / aspect
    return r.x[0] * hm / (height * aspect) - 1, r.x[1] * wm / fwhm - 1, rms


def dense(kind, ext=1.6, n=801):
    """The target as a height map scans it: n points uniform in y over +-ext of its FWHM (bead: of
    its radius)."""
    ys = np.linspace(-ext, ext, n)
    return ys, target(kind, ys)[0]


def rows(kind, spacing, phase, ext=1.6):
    """Rows across the target at spacing (in units of the radius / FWHM), shifted by phase * spacing."""
    ys = (np.arange(-60, 61) + phase) * spacing
    ys = ys[abs(ys) <= ext]
    return ys, target(kind, ys)[0]


def bead_sets():
    """The bead end is judged on its worst reading: the dense scan and rows with one ON the foot."""
    return [dense('bead'), rows('bead', 0.2, 0.0), rows('bead', 0.2, 0.5), rows('bead', 0.13, 0.0)]


def table_of(q):
    """Table from increments (each y at or inside the one before: the controls' y stay in order)."""
    q = np.abs(q)
    y4 = q[0]
    y3 = y4 + q[1]
    y2 = y3 + q[2]
    y1 = y2 + q[3]
    y0 = y1 + q[4]
    return np.array([y0, y1, y2, y3, y4, q[5]])


def increments_of(t):
    return np.array([t[4], t[3] - t[4], t[2] - t[3], t[1] - t[2], t[0] - t[1], t[5]])


def tables_in_source(path=SOURCE):
    text = open(path).read()

    def grab(name):
        m = re.search(name + r'\[[^\]]*\]\s*=\s*\{([^}]*)\}', text)
        return np.array([float(v.strip().rstrip('f')) for v in m.group(1).split(',')])

    default = np.r_[grab('PROFILE_Y_OVER_W'),
                    float(re.search(r'#define PROFILE_SHOULDER_OVER_H ([0-9.]+)f', text).group(1))]
    return {'default': default, 'long': grab('PROFILE_LONG'), 'full': grab('PROFILE_FULL'), 'flat': grab('PROFILE_FLAT'),
            'full_mid': grab('PROFILE_FULL_MID'), 'long_mid': grab('PROFILE_LONG_MID'),
            'full_w': np.exp(grab('PROFILE_FULL_LN_W')), 'full_plain': grab('PROFILE_FULL_PLAIN')}


def scratch_start(kind, ymax):
    """The rms-best table: the table itself fitted by free least squares to the dense target."""
    x0 = {'cosine': [1.09, 1.03, 0.9, 0.656, 0.196, 0.219], 'gaussian': [1.6, 1.4, 1.25, 0.64, 0.2, 0.12],
          'bead': [0.58, 0.58, 0.58, 0.54, 0.23, 0.5], 'trap': [0.6, 0.6, 0.6, 0.58, 0.3, 1.0]}[kind]
    ys, zs = dense(kind)
    lo = np.r_[[0.0] * 6, 0.5, -0.2]
    hi = np.r_[[3.0] * 4, ymax, 2.0, 1.5, 0.2]

    def resid(p):
        y, z = curve(table_of(p[:6]), p[6], 1.0, a=6.0)
        return signed_distance(y, z + p[7], ys, zs)

    p0 = np.clip(np.r_[increments_of(np.array(x0)), 1.0, 0.0], lo + 1e-9, hi - 1e-9)
    r = least_squares(resid, p0, bounds=(lo, hi), x_scale=0.1, diff_step=1e-5, max_nfev=2000)
    return table_of(r.x[:6])


KIND_OF_END = {'default': 'cosine', 'long': 'gaussian', 'full': 'bead', 'full_plain': 'bead', 'flat': 'trap'}


def objective(end, ymax):
    """Objective of an end table: the readings at the truth first (h and FWHM errors over 5e-5), the
    rms second, on the dense target (+-1.6 w; the gaussian +-2.0 w, where it is 5e-4 of its crest); the bead end: the worst reading over bead_sets() over 1e-3, plus a tenth of the rms."""
    kind = KIND_OF_END[end]
    sets = bead_sets() if end == 'full_plain' else [dense(kind, 2.0 if end == 'long' else 1.6)]
    rms0 = [None]

    def f(q):
        t = table_of(q)
        if t[0] > ymax:
            return 1e9
        r = [reading(t, kind, ys, zs) for ys, zs in sets]
        if end == 'full_plain':
            worst = max(max(abs(eh), abs(ew)) for eh, ew, _ in r)
            return (worst / 1e-3) ** 2 + 0.1 * (r[0][2] / 1e-3) ** 2
        eh, ew, rms = r[0]
        if rms0[0] is None:
            rms0[0] = rms
        return (rms / rms0[0]) ** 2 + (eh * eh + ew * ew) / 5e-5 ** 2

    return f


def c_table(v):
    return '{' + ', '.join('%.6ff' % x for x in v) + '}'


def report(name, tab, kind, sets, wts=None):
    """Each set's reading on the points the fit keeps, then on every point (as the tables in the file
    were derived)."""
    for label, (ys, zs) in sets:
        eh, ew, rms = reading(tab, kind, ys, zs, wts=wts)
        ah, aw, _ = reading(tab, kind, ys, zs, foot=False, wts=wts)
        print('  %-8s %-9s %-23s h %+.3f %%  w %+.3f %%  rms %.2g   every point: h %+.3f %%  w %+.3f %%'
              % (name, kind, label, 100 * eh, 100 * ew, rms, 100 * ah, 100 * aw))


def check():
    t = tables_in_source()
    report('default', t['default'], 'cosine', [('dense +-1.6 w', dense('cosine')),
                                              ('dense +-1.5 w', dense('cosine', 1.5))])
    for aspect in (0.1, 0.3):
        ys, zs = dense('cosine')
        eh, ew, _ = reading(t['default'], 'cosine', ys, zs, aspect)
        print('  default  cosine    h/w %.1f               h %+.3f %%  w %+.3f %%' % (aspect, 100 * eh, 100 * ew))
    print('  default  FWHM / w - 1 = %+.2e' % (measure(t['default'])[1] - 1))
    report('long', t['long'], 'gaussian', [('dense +-1.6 w', dense('gaussian')),
                                          ('dense +-2.0 w', dense('gaussian', 2.0))])
    report('flat', t['flat'], 'trap', [('dense +-1.6 w', dense('trap'))])
    for flank in (0.1, 0.3):
        ys, zs = dense('trap%g' % flank)
        eh, ew, _ = reading(t['flat'], 'trap%g' % flank, ys, zs)
        print('  flat     trapezoid flanks %.1f w       h %+.3f %%  w %+.3f %%' % (flank, 100 * eh, 100 * ew))
    labels = ['dense +-1.6 r', 'rows 0.2 r on the foot', 'rows 0.2 r phase 1/2', 'rows 0.13 r on the foot']
    report('full', t['full'], 'bead', list(zip(labels, bead_sets())), wts=t['full_w'])
    report('full', t['full'], 'bead', [('rows %.2f r phase %.2f' % (sp, ph), rows('bead', sp, ph))
                                       for sp in (0.2, 0.13) for ph in (0.25, 0.33)], wts=t['full_w'])
    print('  full: largest distance to the semicircle %.2e r' % np.abs(bead_deviation(t['full'], t['full_w'], 20001)).max())
    for side, end in (('full', 'full_plain'), ('long', 'long')):
        mean = (t['default'] + t[end]) / 2
        print('  %s_mid - straight line mean to %s: max |diff| %.1e' % (side, end, np.abs(t[side + '_mid'] - mean).max()))


def bead_deviation(tab, wts, n=1201):
    """Signed distances between the member (h = 1, the table's y over w = sqrt(3): the FWHM of the
    semicircle of radius 1) and that semicircle on the base, both ways: the member's points to the
    target (radially on the arc, in z beside it), then the arc's points to the member's polyline."""
    y, z = curve(tab, 1.0, np.sqrt(3), a=3.0 * np.sqrt(3), n=2 * n - 1, wts=wts)
    y, z = y[:n], z[:n]  # the left half (the member is symmetric)
    r = np.sqrt(y * y + z * z)
    base = np.where(np.abs(y) >= 1, np.abs(z), np.hypot(np.abs(y) - 1, z))  # to the base beside the arc
    d = np.where(np.abs(r - 1) < base, r - 1, np.where(r < 1, -base, base))
    th = np.linspace(0, np.pi / 2, 200)
    return np.r_[d, signed_distance(y, z, -np.cos(th), np.sin(th))]


def derive_full(evals):
    """The bead end: table and rational weights (points 3, 4, 5) of the member nearest the semicircle
    everywhere (the least largest distance, SLSQP on the epigraph), from the file's end."""
    t = tables_in_source()
    p0 = np.r_[t['full'], np.log(t['full_w'])]

    def unpack(p):
        return p[:6], np.exp(p[6:9])

    def cons(q):
        d = bead_deviation(*unpack(q[:-1]))
        return np.r_[q[-1] - d, q[-1] + d, np.diff(-q[:5])]  # |d| <= e; the y in order
    e0 = np.abs(bead_deviation(*unpack(p0))).max()
    print('start %s weights %s  largest distance %.3g' % (c_table(p0[:6]), c_table(np.exp(p0[6:])), e0), flush=True)
    r = minimize(lambda q: q[-1], np.r_[p0, e0], method='SLSQP', constraints=[dict(type='ineq', fun=cons)],
                 options=dict(maxiter=evals, ftol=1e-14))
    tab, wts = unpack(r.x[:-1])
    print('largest distance %.3g (dense %.3g)  table %s  weights %s' % (
        np.abs(bead_deviation(tab, wts)).max(), np.abs(bead_deviation(tab, wts, 20001)).max(), c_table(tab), c_table(wts)))


def derive(end, evals, scratch):
    if end == 'full':
        return derive_full(evals)
    # flat: the outermost point within 1.0 w before the FWHM scaling (1.103 w after it)
    ymax = {'long': 1.66, 'flat': 1.0}.get(end, 9.0)
    kind = KIND_OF_END[end]
    start = scratch_start(kind, ymax) if scratch else tables_in_source()[end]
    start[0] = min(start[0], ymax)  # the outermost point barely shapes the foot: kept inside the bound
    f = objective(end, ymax)
    print('start %s  objective %.4g' % (c_table(start), f(increments_of(start))), flush=True)
    r = minimize(f, increments_of(start), method='Nelder-Mead',
                 options=dict(maxfev=evals, xatol=1e-7, fatol=1e-6))
    t = table_of(r.x)
    if end in ('default', 'flat'):  # the y scaled so that the FWHM is exactly w
        t = np.r_[t[:5] / measure(t)[1], t[5]]
    print('objective %.4g  table %s' % (r.fun, c_table(t)))


def mids():
    """The middle controls: the straight lines' means to the long end and to the plain B-spline bead
    end (PROFILE_FULL_PLAIN; the rational end PROFILE_FULL only enters near s = 1, core/ridge_profile.c)."""
    t = tables_in_source()
    print('PROFILE_FULL_MID %s' % c_table((t['default'] + t['full_plain']) / 2))
    print('PROFILE_LONG_MID %s' % c_table((t['default'] + t['long']) / 2))


def main(argv):
    if len(argv) >= 1 and argv[0] == 'check':
        check()
    elif len(argv) >= 2 and argv[0] == 'derive' and argv[1] in KIND_OF_END:
        evals = int(argv[argv.index('--evals') + 1]) if '--evals' in argv else 400
        derive(argv[1], evals, '--scratch' in argv)
    elif len(argv) >= 1 and argv[0] == 'mids':
        mids()
    else:
        sys.stderr.write(__doc__)
        return 2
    return 0


if __name__ == '__main__':
    sys.exit(main(sys.argv[1:]))
