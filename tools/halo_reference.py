#!/usr/bin/env python3
"""Independent reference for the wall irradiance of scenes/optics_box.gltf (Fresnel-Kirchhoff).

    python tools/halo_reference.py selftest            # the integrator against closed forms
    python tools/halo_reference.py map --out ref.npz   # reference maps on the `wall` plane's cells
    python tools/halo_reference.py energy              # power through the slit vs power on the wall
    python tools/halo_reference.py compare --ref ref.npz --direct nd.exr A.exr [B.exr ...]

Needs numpy (and scipy for `selftest`, OpenEXR for `compare`): run it with a
Python that has them, e.g. /work/sionna/venv/bin/python.  --help works without.

What it computes (docs/OPTICS_BOX.md has the method, the checks and the
numbers).  The spot light of the scene is a point source S = (0, 1, 0.95) m of
radiant intensity I = 20000 W/sr (the whole slit lies inside the inner cone,
so the falloff is 1 there): the incident field is U_inc = A0 e^{iks}/s with
|A0|^2 = I, so |U_inc|^2 is the irradiance normal to the wave in W m^-2.  The
field behind the screen is the Fresnel-Kirchhoff integral over the aperture A
(the slit, a thin aperture in the plane z = 0),

    U(P) = A0/(i lambda) \\int_A e^{ik(s + r)}/(s r) (cos_s + cos_r)/2 dA,

s = |Q - S|, r = |P - Q|, cosines against the screen normal.  The planar
irradiance on the wall (normal +z) is |U|^2 times the cosine of the
direction of travel, applied per contribution (each piece's field is
weighted by sqrt(cos_r)); this is what fsdiff's `hemisphere` plane records.

Quadrature.  The slit (the band between the hexagram of circumradius R_out
and the one of R_in; the brief's slit is 0.18 / 0.178 m) is cut into its 12
straight strips (quadrilaterals between an outer and an inner edge, joined at
the corners along the lines from outer to inner vertex), and each strip into
slices across its length: 1 mm long in the middle, 0.1 mm in the corner
zones where the strip's ends are slanted.  Inside a slice the phase
k(s + r) is expanded to first order about the slice's centre, so the slice
integrates exactly to  area x sinc(beta_t l/2) sinc(beta_u W/2)  (beta_t,
beta_u the phase gradients along and across the strip, l and W its length
and width).  The neglected second-order phase is at most
k (1/s + 1/r) (l/2)^2 / 2 = 0.016 rad for l = W = 1 mm: the Fraunhofer
approximation holds across each 1 mm x 1 mm piece (w^2/(lambda z) = 0.01),
while along the 10 cm strip (Fresnel number ~400) the pieces are summed with
their exact phases, so no Fresnel approximation is made along the length.
The slices' own second-order phase is kept to first order (a sinc plus a
correction term, `slab`): without it, 1 mm slices summed along a chirp come
out 1.2 % low; with it the error is 4e-5.

`selftest` checks this integrator against (1) the exact paraxial closed form
of an infinitely long straight strip (Fresnel integrals: |U/U_free|^2 =
|F(nu2) - F(nu1)|^2 / 2), for a 1 mm strip (Fraunhofer across) and a 20 mm
strip (Fresnel across, knife-edge fringes), (2) brute-force 2D quadrature of
the exact integrand over one hexagram strip at a few wall points, and (3)
halving every slice.
"""

from __future__ import annotations

import argparse
import json
import math
import sys
import time

LAMBDA = 1e-4                 # m
I0 = 20000.0                  # W/sr
SOURCE = (0.0, 1.0, 0.95)     # m
CENTER = (0.0, 1.0)           # star centre (x, y) in the screen plane z = 0, m
WALL_Z = -0.999               # the `wall` plane (the wall itself is at z = -1)
R_OUT, SLIT_W = 0.18, 1e-3    # m
THICKNESS = 1e-3              # screen, m (for the projected aperture)
PLANE_SIZE, CELLS = 1.0, 256  # the `wall` plane: 1 m x 1 m, 256 x 256 cells
SQ3 = math.sqrt(3.0)

np = None


def need_numpy():
    global np
    try:
        import numpy
    except ImportError:
        sys.exit("halo_reference.py needs numpy: run it with e.g. /work/sionna/venv/bin/python")
    np = numpy


# --------------------------------------------------------------------------
# apertures: lists of rectangular slices (centre, t, u, l, W, strip index)

class Pieces:
    def __init__(self, q, t, u, l, w, strip):
        self.q = np.asarray(q, float)          # (M, 2) centre in the screen plane (world x, y), m
        self.t = np.asarray(t, float)          # (M, 2) unit vector along the slice's length
        self.u = np.asarray(u, float)          # (M, 2) unit vector across
        self.l = np.asarray(l, float)          # (M,) length along t, m
        self.w = np.asarray(w, float)          # (M,) width along u, m
        self.strip = np.asarray(strip, int)    # (M,) group for the incoherent sum
        order = np.argsort(self.strip, kind="stable")
        for k in ("q", "t", "u", "l", "w", "strip"):
            setattr(self, k, getattr(self, k)[order])
        self.groups, self.starts = np.unique(self.strip, return_index=True)

    @property
    def area(self):
        return float(np.sum(self.l * self.w))


def hexagram(r_out):
    out = []
    for k in range(12):
        a = math.pi / 2 + k * math.pi / 6
        r = r_out if k % 2 == 0 else r_out / SQ3
        out.append((CENTER[0] + r * math.cos(a), CENTER[1] + r * math.sin(a)))
    return out


def strip_slices(vo0, vo1, vi0, vi1, l_mid, l_end):
    """Slices of the quadrilateral vo0 -> vo1 (outer edge), vi1 -> vi0 (inner
    edge, parallel, on the left of the outer edge)."""
    vo0, vo1, vi0, vi1 = (np.array(v, float) for v in (vo0, vo1, vi0, vi1))
    L = np.linalg.norm(vo1 - vo0)
    t = (vo1 - vo0) / L
    u = np.array([-t[1], t[0]])
    w = float(np.dot(vi0 - vo0, u))
    assert w > 0 and abs(np.dot(vi1 - vo0, u) - w) < 1e-12
    ta, tb = float(np.dot(vi0 - vo0, t)), float(np.dot(vi1 - vo0, t))
    # u-range at t: the quad is {0 <= u <= w, ta u/w <= t - 0 ... }; boundaries
    # t_lo(u) = ta u / w, t_hi(u) = L + (tb - L) u / w (both linear in u)
    def urange(tc):
        lo, hi = 0.0, w
        # t >= ta u / w
        if ta > 0:
            hi = min(hi, tc * w / ta)
        elif ta < 0:
            lo = max(lo, tc * w / ta)
        elif tc < 0:
            hi = -1.0
        # t <= L + (tb - L) u / w
        d = tb - L
        if d < 0:
            hi = min(hi, (tc - L) * w / d)
        elif d > 0:
            lo = max(lo, (tc - L) * w / d)
        elif tc > L:
            hi = -1.0
        return lo, hi
    t0, t1 = min(0.0, ta), max(L, tb)
    brk = sorted({t0, t1, 0.0, L, ta, tb})
    qs, ls, ws = [], [], []
    for a, b in zip(brk, brk[1:]):
        if b - a < 1e-15:
            continue
        end_zone = not (a >= max(0.0, ta) - 1e-15 and b <= min(L, tb) + 1e-15)
        step = l_end if end_zone else l_mid
        n = max(1, int(math.ceil((b - a) / step - 1e-9)))
        for i in range(n):
            tc = a + (i + 0.5) * (b - a) / n
            lo, hi = urange(tc)
            if hi <= lo:
                continue
            qs.append(vo0 + tc * t + 0.5 * (lo + hi) * u)
            ls.append((b - a) / n)
            ws.append(hi - lo)
    return qs, [t] * len(qs), [u] * len(qs), ls, ws


def star_slit(r_out=R_OUT, r_in=R_OUT - 2 * SLIT_W, l_mid=1e-3, l_end=1e-4):
    """The band between the hexagrams of circumradius r_out and r_in as
    slices; strip k lies along the outer edge from vertex k to k + 1 (vertex 0
    the top tip, counter-clockwise)."""
    vo, vi = hexagram(r_out), hexagram(r_in)
    Q, T, U, L, W, S = [], [], [], [], [], []
    for k in range(12):
        q, t, u, l, w = strip_slices(vo[k], vo[(k + 1) % 12], vi[k], vi[(k + 1) % 12], l_mid, l_end)
        Q += q; T += t; U += u; L += l; W += w; S += [k] * len(q)
    return Pieces(Q, T, U, L, W, S)


def projected_radii(thickness=THICKNESS):
    """The opening that the thick screen leaves for rays from S: the back
    face's hole (R_OUT scaled from the axis by 0.95 / 0.9505 onto z = 0 for
    1 mm) and the front face's island (scaled by 0.95 / 0.9495)."""
    h = SOURCE[2]
    return R_OUT * h / (h + thickness / 2), (R_OUT - 2 * SLIT_W) * h / (h - thickness / 2)


def strip_rectangle(x0, x1, y0, y1, l_mid=1e-3, w_piece=1e-3):
    """A rectangle in the screen plane tiled by l_mid x w_piece slices (tests)."""
    nx = max(1, int(round((x1 - x0) / w_piece)))
    ny = max(1, int(round((y1 - y0) / l_mid)))
    xs = x0 + (np.arange(nx) + 0.5) * (x1 - x0) / nx
    ys = y0 + (np.arange(ny) + 0.5) * (y1 - y0) / ny
    X, Y = np.meshgrid(xs, ys, indexing="ij")
    M = X.size
    return Pieces(np.stack([X.ravel(), Y.ravel()], 1), np.tile([0.0, 1.0], (M, 1)),
                  np.tile([-1.0, 0.0], (M, 1)), np.full(M, (y1 - y0) / ny), np.full(M, (x1 - x0) / nx),
                  np.zeros(M, int))


# --------------------------------------------------------------------------
# the integral

def fields(P, pc: Pieces, source=SOURCE, lam=LAMBDA, intensity=I0, batch=None):
    """Per-group fields (N, G) complex, in sqrt(W) / m, at points P (N, 3),
    already weighted by sqrt(cos) of the wall normal (+z): the planar
    irradiance of group g alone is |F[:, g]|^2."""
    P = np.atleast_2d(np.asarray(P, float))
    k = 2 * math.pi / lam
    S = np.asarray(source, float)
    qx, qy = pc.q[:, 0], pc.q[:, 1]
    sx, sy, sz = qx - S[0], qy - S[1], -S[2]
    s = np.sqrt(sx * sx + sy * sy + sz * sz)
    ts = (pc.t[:, 0] * sx + pc.t[:, 1] * sy) / s         # t . (Q - S)/s
    us = (pc.u[:, 0] * sx + pc.u[:, 1] * sy) / s
    cos_s = S[2] / s
    amp = math.sqrt(intensity) / (1j * lam) * pc.l * pc.w / s
    phase_s = (k * s) % (2 * math.pi)
    M = len(s)
    if batch is None:
        batch = max(1, int(4e5 // M))
    out = np.empty((len(P), len(pc.groups)), complex)
    for b0 in range(0, len(P), batch):
        p = P[b0:b0 + batch]
        dx = p[:, 0:1] - qx[None, :]
        dy = p[:, 1:2] - qy[None, :]
        dz = p[:, 2:3]                                  # Q_z = 0
        r = np.sqrt(dx * dx + dy * dy + dz * dz)
        inv_r = 1.0 / r
        tr = (pc.t[None, :, 0] * dx + pc.t[None, :, 1] * dy) * inv_r   # t . (P - Q)/r
        ur = (pc.u[None, :, 0] * dx + pc.u[None, :, 1] * dy) * inv_r
        cos_r = -dz * inv_r
        bt = k * (ts[None, :] - tr)                     # d phase / d t
        bu = k * (us[None, :] - ur)
        # second derivatives of the phase along and across: k (1 - (t.d)^2) (1/s + ...)
        ct = 0.5 * k * ((1 - ts * ts)[None, :] / s[None, :] + (1 - tr * tr) * inv_r)
        cu = 0.5 * k * ((1 - us * us)[None, :] / s[None, :] + (1 - ur * ur) * inv_r)
        val = slab(bt, ct, pc.l[None, :]) * slab(bu, cu, pc.w[None, :])
        val *= 0.5 * (cos_s[None, :] + cos_r) * np.sqrt(cos_r) * inv_r
        ph = phase_s[None, :] + (k * r) % (2 * math.pi)
        v = amp[None, :] * val * np.exp(1j * ph)
        out[b0:b0 + batch] = np.add.reduceat(v, pc.starts, axis=1)
    return out


def g2(x):
    """(1/2) int_{-1}^{1} s^2 e^{i x s} ds = int_0^1 s^2 cos(x s) ds."""
    ax = np.abs(x)
    out = np.empty_like(x)
    sm = ax < 0.2
    xs = x[sm] ** 2
    out[sm] = 1 / 3 - xs / 10 + xs * xs / 168 - xs ** 3 / 6480
    xl = x[~sm]
    sn, cs = np.sin(xl), np.cos(xl)
    out[~sm] = sn / xl + 2 * cs / xl ** 2 - 2 * sn / xl ** 3
    return out


def slab(b, c, length):
    """int_{-l/2}^{l/2} e^{i (b x + c x^2)} dx / l to first order in c (l/2)^2
    (<= 0.016 here): sinc(b l/2) + i c (l/2)^2 g2(b l/2).  The first-order
    term matters: without it the sum of 1 mm slices along a chirp is 1.2 %
    low (the slices' own quadratic phase adds up where their sincs are
    small); with it the residual is 4e-5 (1D test against Fresnel integrals)."""
    x = b * (0.5 * length)
    return np.sinc(x / math.pi) + 1j * c * (0.5 * length) ** 2 * g2(x)


def brute_force_strip(P, vo0, vo1, vi0, vi1, nt=200000, nu=24):
    """Exact integrand (no expansion) on a midpoint grid over one quad, for
    the self-test: t along the outer edge, u across; the quad's slanted ends
    are handled by the u-range at each t."""
    k = 2 * math.pi / LAMBDA
    vo0, vo1, vi0, vi1 = (np.array(v, float) for v in (vo0, vo1, vi0, vi1))
    L = np.linalg.norm(vo1 - vo0)
    t = (vo1 - vo0) / L
    u = np.array([-t[1], t[0]])
    w = float(np.dot(vi0 - vo0, u))
    ta, tb = float(np.dot(vi0 - vo0, t)), float(np.dot(vi1 - vo0, t))
    t0, t1 = min(0.0, ta), max(L, tb)
    S = np.asarray(SOURCE)
    res = []
    uu = (np.arange(nu) + 0.5) / nu                     # fraction of the local u-range
    for p in np.atleast_2d(P):
        acc = 0j
        chunk = 20000
        for c0 in range(0, nt, chunk):
            tc = t0 + (np.arange(c0, min(nt, c0 + chunk)) + 0.5) * (t1 - t0) / nt
            lo = np.zeros_like(tc)
            hi = np.full_like(tc, w)
            if ta > 0:
                hi = np.minimum(hi, tc * w / ta)
            elif ta < 0:
                lo = np.maximum(lo, tc * w / ta)
            d = tb - L
            if d < 0:
                hi = np.minimum(hi, (tc - L) * w / d)
            elif d > 0:
                lo = np.maximum(lo, (tc - L) * w / d)
            width = np.clip(hi - lo, 0, None)
            ucoord = lo[:, None] + width[:, None] * uu[None, :]
            qx = vo0[0] + tc[:, None] * t[0] + ucoord * u[0]
            qy = vo0[1] + tc[:, None] * t[1] + ucoord * u[1]
            s = np.sqrt((qx - S[0]) ** 2 + (qy - S[1]) ** 2 + S[2] ** 2)
            r = np.sqrt((p[0] - qx) ** 2 + (p[1] - qy) ** 2 + p[2] ** 2)
            cos_r = -p[2] / r
            f = np.exp(1j * k * (s + r)) / (s * r) * 0.5 * (S[2] / s + cos_r) * np.sqrt(cos_r)
            dA = ((t1 - t0) / nt) * width[:, None] / nu
            acc += np.sum(f * dA)
        res.append(math.sqrt(I0) / (1j * LAMBDA) * acc)
    return np.array(res)


# --------------------------------------------------------------------------
# the wall plane's cells

def cell_points(sub=2, rows=None, cols=None, jitter=None):
    """World points of the `wall` plane: sub x sub points in each cell of the
    given rows / columns (default all), fsdiff's layout: row 0 the +y edge,
    column 0 the -x edge.  Returns (points (nr, nc, sub*sub, 3))."""
    n = CELLS
    rows = np.arange(n) if rows is None else np.asarray(rows)
    cols = np.arange(n) if cols is None else np.asarray(cols)
    h = PLANE_SIZE / n
    off = (np.arange(sub) + 0.5) / sub
    fx, fy = np.meshgrid(off, off, indexing="ij")
    fx, fy = fx.ravel(), fy.ravel()
    x = -PLANE_SIZE / 2 + (cols[None, :, None] + fx[None, None, :]) * h
    y = 1.0 + PLANE_SIZE / 2 - (rows[:, None, None] + fy[None, None, :]) * h
    if jitter is not None:
        x = x + (jitter.random((len(rows), len(cols), sub * sub)) - 0.5) * h / sub
        y = y + (jitter.random((len(rows), len(cols), sub * sub)) - 0.5) * h / sub
    x, y = np.broadcast_arrays(x, y)
    return np.stack([x, y, np.full(x.shape, WALL_Z)], -1)


def geometric_direct(P):
    """Planar irradiance of the unobstructed spot at points P (W m^-2)."""
    d = np.asarray(P) - np.asarray(SOURCE)
    r2 = np.sum(d * d, -1)
    return I0 * (-d[..., 2] / np.sqrt(r2)) / r2


# --------------------------------------------------------------------------
# commands

def cmd_selftest(args):
    from scipy.special import fresnel
    ok = True
    print("1) infinitely long straight strip along y at z = 0 (3 m long), source on its "
          "axis 0.95 m above, points on z = %g: against the paraxial closed form" % WALL_Z)
    a, b = SOURCE[2], -WALL_Z
    Le = a * b / (a + b)
    for width, xmax, npts in ((1e-3, 0.15, 61), (20e-3, 0.04, 81)):
        pc = strip_rectangle(-width / 2, width / 2, SOURCE[1] - 1.5, SOURCE[1] + 1.5)
        X = np.linspace(-xmax, xmax, npts)
        P = np.stack([X, np.full_like(X, SOURCE[1]), np.full_like(X, WALL_Z)], 1)
        t0 = time.time()
        E = np.abs(fields(P, pc)[:, 0]) ** 2
        xg = X * a / (a + b)                            # where S-P crosses the screen
        scale = math.sqrt(2 / (LAMBDA * Le))
        C2, S2 = fresnel((width / 2 - xg) * scale)
        C1, S1 = fresnel((-width / 2 - xg) * scale)
        ratio = ((C2 - C1) ** 2 + (S2 - S1) ** 2) / 2
        Efree = geometric_direct(P)
        ref = ratio * Efree
        near = np.abs(X) <= 0.03
        err_near = np.max(np.abs(E[near] - ref[near])) / np.max(ref)
        err_all = np.max(np.abs(E - ref)) / np.max(ref)
        rel_near = np.max(np.abs(E[near] / ref[near] - 1)[ref[near] > 0.01 * ref.max()])
        print("   w = %4.1f mm (Fresnel number across w^2/(lambda L_e) = %.3f): %d pieces, %.1f s; "
              "peak %.4g W/m^2 (closed form %.4g); max |diff| / peak: %.2e for |X| <= 3 cm, "
              "%.2e for |X| <= %g cm; max relative error where E > 1 %% of the peak, |X| <= 3 cm: %.2e"
              % (width * 1e3, width ** 2 / (LAMBDA * Le), len(pc.l), time.time() - t0, E.max(),
                 ref.max(), err_near, err_all, xmax * 100, rel_near))
        ok &= err_near < 5e-3
        if width > 2e-3:
            # the Fresnel (knife-edge-like) fringes inside the geometric image
            inside = np.abs(xg) < width / 2 - 1.5 / scale
            print("      fringes inside the image: E / E_free from %.3f to %.3f (closed form %.3f to %.3f)"
                  % ((E / Efree)[inside].min(), (E / Efree)[inside].max(), ratio[inside].min(),
                     ratio[inside].max()))
    print("   (beyond |X| = 3 cm the paraxial closed form itself is off by the neglected "
          "quartic phase; the 1 mm strip there is checked against brute force below)")

    print("2) one strip of the hexagram slit (strip 7, a bottom edge), exact integrand by brute force "
          "(2D midpoint grid 2e5 x 24) against the sliced integrator")
    vo, vi = hexagram(R_OUT), hexagram(R_OUT - 2 * SLIT_W)
    kk = 7
    pc = star_slit()
    sel = pc.strip == kk
    sub = Pieces(pc.q[sel], pc.t[sel], pc.u[sel], pc.l[sel], pc.w[sel], pc.strip[sel])
    mid = 0.5 * (np.array(vo[kk]) + np.array(vo[(kk + 1) % 12]))
    Mg = (SOURCE[2] - WALL_Z) / SOURCE[2]
    img = np.array([CENTER[0], CENTER[1]]) + Mg * (mid - np.array(CENTER))
    tips = np.array(CENTER) + Mg * (np.array(vo[kk]) - np.array(CENTER))
    pts = [(img[0], img[1] + 0.0), (img[0], img[1] - 0.03), (img[0], img[1] - 0.1), (img[0], img[1] + 0.05),
           (tips[0] - 0.05, tips[1] - 0.05), (img[0] + 0.3, img[1] - 0.02)]
    P = np.array([(x, y, WALL_Z) for x, y in pts])
    t0 = time.time()
    Ebf = np.abs(brute_force_strip(P, vo[kk], vo[(kk + 1) % 12], vi[kk], vi[(kk + 1) % 12])) ** 2
    tbf = time.time() - t0
    Esl = np.abs(fields(P, sub)[:, 0]) ** 2
    fine = star_slit(l_mid=0.5e-3, l_end=0.5e-4)
    sel = fine.strip == kk
    subf = Pieces(fine.q[sel], fine.t[sel], fine.u[sel], fine.l[sel], fine.w[sel], fine.strip[sel])
    Efi = np.abs(fields(P, subf)[:, 0]) ** 2
    for p, e1, e2, e3 in zip(pts, Ebf, Esl, Efi):
        print("   wall (%.4f, %.4f): brute force %.6g, sliced %.6g (%+.2e), slices halved %.6g (%+.2e) W/m^2"
              % (p[0], p[1], e1, e2, e2 / e1 - 1, e3, e3 / e1 - 1))
        ok &= abs(e2 / e1 - 1) < 0.01 or abs(e2 - e1) < 1e-4 * Ebf.max()
    print("   (brute force %.0f s; required: within 1 %% or within 1e-4 of the largest value, i.e. "
          "-40 dB: the last two points are a zero of the sinc across and a point 0.3 m along the edge's "
          "line, 1e-7 of the peak)" % tbf)
    print("3) area of the slices: %.9e m^2 (polygon: %.9e)" % (pc.area, hexagram_area(R_OUT) - hexagram_area(R_OUT - 2 * SLIT_W)))
    ok &= abs(pc.area / (hexagram_area(R_OUT) - hexagram_area(R_OUT - 2 * SLIT_W)) - 1) < 1e-9
    print("selftest: %s" % ("PASS" if ok else "FAIL"))
    return 0 if ok else 1


def hexagram_area(r):
    v = hexagram(r)
    return 0.5 * abs(sum(v[i][0] * v[(i + 1) % 12][1] - v[(i + 1) % 12][0] * v[i][1] for i in range(12)))


def aperture(args):
    if args.aperture == "thin":
        return R_OUT, R_OUT - 2 * SLIT_W
    return projected_radii(args.thickness)


def aperture_power(pc):
    S = np.asarray(SOURCE)
    s2 = (pc.q[:, 0] - S[0]) ** 2 + (pc.q[:, 1] - S[1]) ** 2 + S[2] ** 2
    return float(np.sum(I0 * (S[2] / np.sqrt(s2)) / s2 * pc.l * pc.w))


def cmd_map(args):
    ro, ri = aperture(args)
    pc = star_slit(ro, ri)
    print("aperture %s: R_out %.6f m, R_in %.6f m, width %.4f mm, area %.6e m^2, %d slices, "
          "power through it %.4f W" % (args.aperture, ro, ri, (ro - ri) / 2 * 1e3, pc.area, len(pc.l),
                                        aperture_power(pc)))
    n = CELLS
    t0 = time.time()
    # incoherent and coherent per cell, sub x sub points per cell
    inc = np.zeros((n, n))
    coh = np.zeros((n, n))
    rows_per = max(1, args.rows_per_batch)
    for r0 in range(0, n, rows_per):
        rows = np.arange(r0, min(n, r0 + rows_per))
        P = cell_points(args.sub, rows=rows)
        F = fields(P.reshape(-1, 3), pc)
        Ei = np.sum(np.abs(F) ** 2, 1).reshape(P.shape[:3]).mean(-1)
        Ec = np.abs(np.sum(F, 1)) ** 2
        inc[rows] = Ei
        coh[rows] = Ec.reshape(P.shape[:3]).mean(-1)
        if r0 % 32 == 0:
            print("  rows %d..%d  %.0f s" % (rows[0], rows[-1], time.time() - t0), flush=True)
    cpu = time.process_time()
    np.savez_compressed(args.out, incoherent=inc, coherent=coh, r_out=ro, r_in=ri, sub=args.sub,
                        aperture=args.aperture, power=aperture_power(pc), area=pc.area,
                        cpu_seconds=cpu)
    print("wrote %s (%.0f s wall, %.0f s CPU)" % (args.out, time.time() - t0, cpu))
    return 0


def cmd_energy(args):
    ro, ri = aperture(args)
    pc = star_slit(ro, ri)
    P_ap = aperture_power(pc)
    half, step = args.half, args.step
    xs = np.arange(-half + step / 2, half, step)
    X, Y = np.meshgrid(xs, xs, indexing="ij")
    P = np.stack([X.ravel(), 1.0 + Y.ravel(), np.full(X.size, WALL_Z)], 1)
    t0 = time.time()
    E = np.sum(np.abs(fields(P, pc)) ** 2, 1).reshape(X.shape)
    tot = E.sum() * step * step
    inner = (np.abs(X) < 0.5) & (np.abs(Y) < 0.5)
    print("aperture %s: power through the slit %.4f W (area %.6e m^2)" % (args.aperture, P_ap, pc.area))
    print("incoherent sum integrated over the wall |x|, |y - 1| < %.2f m (%.0f mm grid): %.4f W = %.4f of it; "
          "over the 1 m x 1 m plane: %.4f W; %.0f s" % (half, step * 1e3, tot, tot / P_ap,
                                                         E[inner].sum() * step * step, time.time() - t0))
    return 0


# --------------------------------------------------------------------------
# comparison

def read_exr(path):
    import OpenEXR
    f = OpenEXR.File(path)
    return np.asarray(f.channels()["E"].pixels, float)


def cell_centres():
    h = PLANE_SIZE / CELLS
    c = (np.arange(CELLS) + 0.5) * h
    x = -PLANE_SIZE / 2 + c
    y = 1.0 + PLANE_SIZE / 2 - c
    return np.meshgrid(x, y)         # X[row, col], Y[row, col]


def outline_geometry(r_out=R_OUT, r_in=R_OUT - 2 * SLIT_W):
    """Image of the slit's centre line on the wall (magnified from S):
    12 segments; and the distance of each cell centre from it, with the
    nearest segment and the position along it (0..1)."""
    Mg = (SOURCE[2] - WALL_Z) / SOURCE[2]
    rc = 0.5 * (r_out + r_in)
    v = [np.array(CENTER) + Mg * (np.array(p) - np.array(CENTER)) for p in hexagram(rc)]
    X, Y = cell_centres()
    best = np.full(X.shape, np.inf)
    seg = np.zeros(X.shape, int)
    frac = np.zeros(X.shape)
    for k in range(12):
        a, b = v[k], v[(k + 1) % 12]
        d = b - a
        tt = np.clip(((X - a[0]) * d[0] + (Y - a[1]) * d[1]) / np.dot(d, d), 0, 1)
        dist = np.hypot(X - a[0] - tt * d[0], Y - a[1] - tt * d[1])
        m = dist < best
        best[m], seg[m], frac[m] = dist[m], k, tt[m]
    inside = inside_polygon(X, Y, v)
    return v, best, seg, frac, inside, Mg


def inside_polygon(X, Y, v):
    ins = np.zeros(X.shape, bool)
    n = len(v)
    for i in range(n):
        a, b = v[i], v[(i + 1) % n]
        cond = ((a[1] > Y) != (b[1] > Y)) & (X < (b[0] - a[0]) * (Y - a[1]) / (b[1] - a[1] + 1e-300) + a[0])
        ins ^= cond
    return ins


def profile(E, v, k, half_len, offsets, bin_w):
    """Mean of E over cells whose centre lies within half_len of the middle
    of image segment k along it and within +-bin_w/2 of each offset across
    it (offset > 0: outward, away from the star's inside)."""
    X, Y = cell_centres()
    a, b = v[k], v[(k + 1) % 12]
    t = (b - a) / np.linalg.norm(b - a)
    n_out = np.array([t[1], -t[0]])         # right of a CCW outline: outward
    m = 0.5 * (a + b)
    along = (X - m[0]) * t[0] + (Y - m[1]) * t[1]
    across = (X - m[0]) * n_out[0] + (Y - m[1]) * n_out[1]
    out = []
    for o in offsets:
        sel = (np.abs(along) <= half_len) & (np.abs(across - o) <= bin_w / 2)
        out.append((E[sel].mean() if sel.any() else np.nan, int(sel.sum())))
    return out


def cmd_compare(args):
    ref = np.load(args.ref)
    inc, coh = ref["incoherent"], ref["coherent"]
    maps = [read_exr(p) for p in args.renders]
    directs = [read_exr(p) for p in args.direct] if args.direct else []
    if directs and len(directs) not in (1, len(maps)):
        sys.exit("--direct: give one file, or one per render (in the same order)")
    directs = directs * len(maps) if len(directs) == 1 else directs
    direct = directs[0] if directs else None
    h = PLANE_SIZE / CELLS
    A = h * h
    v, dist, seg, frac, inside, Mg = outline_geometry(float(ref["r_out"]), float(ref["r_in"]))
    res = {"renders": args.renders, "reference": args.ref}
    P_ap = float(ref["power"])
    print("reference aperture %s: power through the slit %.4f W" % (str(ref["aperture"]), P_ap))

    def pm(vals):
        vals = np.asarray(vals, float)
        if len(vals) < 2:
            return "%.4g" % vals[0]
        return "%.4g +- %.2g" % (vals.mean(), abs(vals[0] - vals[1]) / 2)

    # --- (b) powers
    img = dist <= args.image_halfwidth
    def powers(E):
        return {"plane": E.sum() * A, "image": E[img].sum() * A, "halo": E[~img].sum() * A}
    pr_i, pr_c = powers(inc), powers(coh)
    pf = [powers(E) for E in maps]
    print("\n(b) powers on the 1 m x 1 m plane (W); 'image' = cells within %.1f mm of the image of the "
          "slit's centre line (the geometric image is %.2f mm wide)"
          % (args.image_halfwidth * 1e3, Mg * (float(ref["r_out"]) - float(ref["r_in"])) / 2 * 1e3))
    print("   %-22s %10s %10s %10s %10s" % ("", "plane", "image", "halo", "halo/image"))
    for name, p in (("reference incoherent", pr_i), ("reference coherent", pr_c)):
        print("   %-22s %10.4f %10.4f %10.4f %10.3f" % (name, p["plane"], p["image"], p["halo"], p["halo"] / p["image"]))
    for p, name in zip(pf, args.renders):
        print("   %-22s %10.4f %10.4f %10.4f %10.3f" % (name[-22:], p["plane"], p["image"], p["halo"], p["halo"] / p["image"]))
    if direct is not None:
        pds = [powers(D) for D in directs]
        for pd, name in zip(pds, args.direct * (len(maps) if len(args.direct) == 1 else 1)):
            print("   %-22s %10.4f %10.4f %10.4f" % (("direct " + name)[-22:], pd["plane"], pd["image"], pd["halo"]))
        pd = pds[0]
        for p, pd, name in zip(pf, pds, args.renders):
            dif = {k: p[k] - pd[k] for k in p}
            print("   %-22s %10.4f %10.4f %10.4f   (render minus direct: the diffracted light)"
                  % (("diffracted " + name)[-22:], dif["plane"], dif["image"], dif["halo"]))
        res["direct"] = pd
    res["powers"] = {"ref_incoherent": pr_i, "ref_coherent": pr_c, "fsdiff": pf}

    # --- (a) profile across the middle of strip args.edge
    offs = np.arange(-args.inside, args.outside + 1e-9, args.bin)
    print("\n(a) profile across the middle of image edge %d (mean over cells within %.0f mm of the "
          "middle along it, bins %.1f mm across; offset > 0 outward; deflection = offset / %.3f m)"
          % (args.edge, args.half_len * 1e3, args.bin * 1e3, -WALL_Z))
    pi = profile(inc, v, args.edge, args.half_len, offs, args.bin)
    pcoh = profile(coh, v, args.edge, args.half_len, offs, args.bin)
    pfs = [profile(E, v, args.edge, args.half_len, offs, args.bin) for E in maps]
    pdirs = [profile(D, v, args.edge, args.half_len, offs, args.bin) for D in directs] if directs else None
    print("   %8s %8s %12s %12s %18s %18s %9s %6s" % ("offset", "defl.", "ref incoh", "ref coh",
                                                   "fsdiff", "fsdiff-direct", "dB f/ref", "cells"))
    rows = []
    for j, o in enumerate(offs):
        fv = [p[j][0] for p in pfs]
        fd = [p[j][0] - q[j][0] for p, q in zip(pfs, pdirs)] if pdirs is not None else fv
        db = 10 * np.log10(np.mean(fd) / pi[j][0]) if np.mean(fd) > 0 else float("nan")
        rows.append({"offset_m": o, "ref_incoherent": pi[j][0], "ref_coherent": pcoh[j][0],
                     "fsdiff": fv, "fsdiff_minus_direct": fd, "cells": pi[j][1]})
        print("   %7.1fmm %8.4f %12.4g %12.4g %18s %18s %9.2f %6d"
              % (o * 1e3, o / -WALL_Z, pi[j][0], pcoh[j][0], pm(fv), pm(fd), db, pi[j][1]))
    res["profile"] = rows

    # --- (a2) the same across all 12 edges: mean over cells by signed distance from the outline
    X, Y = cell_centres()
    sd = np.where(inside, -dist, dist)
    disc = np.hypot(X - CENTER[0], Y - CENTER[1]) < PLANE_SIZE / 2
    print("\n(a2) all 12 edges: mean over the cells of the disc r < %.2f m about the star's centre by "
          "signed distance from the image of the slit's centre line (outside > 0), %.1f mm bins, "
          "cells within %.1f mm of the line left out; fsdiff minus direct"
          % (PLANE_SIZE / 2, args.bin * 1e3, args.image_halfwidth * 1e3))
    print("   %8s %6s %10s %10s %18s %14s" % ("distance", "cells", "ref incoh", "ref coh", "fsdiff-direct", "dB vs incoh"))
    rows2 = []
    for a in np.arange(-args.inside, args.outside, args.bin):
        sel = disc & (sd >= a) & (sd < a + args.bin) & (dist > args.image_halfwidth)
        if not sel.any():
            continue
        fd = [E[sel].mean() - (D[sel].mean() if directs else 0) for E, D in zip(maps, directs or [0] * len(maps))]
        ri, rc = inc[sel].mean(), coh[sel].mean()
        print("   %7.0fmm %6d %10.4g %10.4g %18s %+14.2f" % ((a + args.bin / 2) * 1e3, sel.sum(), ri, rc, pm(fd),
                                                       10 * np.log10(np.mean(fd) / ri)))
        rows2.append({"distance_m": a + args.bin / 2, "cells": int(sel.sum()), "ref_incoherent": ri,
                      "ref_coherent": rc, "fsdiff_minus_direct": fd})
    res["all_edges"] = rows2

    # --- (c) angular dependence at fixed distance from the outline image
    X, Y = cell_centres()
    theta = np.degrees(np.arctan2(Y - CENTER[1], X - CENTER[0]))
    phi = np.mod(theta - 90.0, 60.0)
    phi = np.minimum(phi, 60.0 - phi)          # 0: towards a tip, 30: towards a concave vertex
    nb = args.angle_bins
    edges_phi = np.linspace(0, 30, nb + 1)
    print("\n(c) halo at distance d outside the star's image (cells whose centre is d +- %.1f mm from the "
          "image of the slit's centre line), by polar angle about the star's centre folded onto "
          "[0, 30] deg (0: straight out from a tip, 30: into the notch at a concave vertex; 12 copies "
          "averaged), fsdiff with the direct light subtracted" % (args.bin / 2 * 1e3))
    out_c = []
    for d in args.distances:
        band = (~inside) & (np.abs(dist - d) <= args.bin / 2)
        # the polar angle of the point d outward from edge 7's middle
        a, b = v[7], v[8]
        t = (b - a) / np.linalg.norm(b - a)
        pmid = 0.5 * (a + b) + d * np.array([t[1], -t[0]])
        th = math.degrees(math.atan2(pmid[1] - CENTER[1], pmid[0] - CENTER[0]))
        ph = (th - 90.0) % 60.0
        ph = min(ph, 60.0 - ph)
        jmid = min(nb - 1, int(ph / 30 * nb))
        def along(E):
            return np.array([E[band & (phi >= edges_phi[i]) & (phi < edges_phi[i + 1])].mean()
                             if np.any(band & (phi >= edges_phi[i]) & (phi < edges_phi[i + 1])) else np.nan
                             for i in range(nb)])
        ri_, rc_ = along(inc), along(coh)
        fs_ = [along(E) - (along(D) if directs else 0) for E, D in zip(maps, directs or [0] * len(maps))]
        print("   d = %3.0f mm (the edge middle's perpendicular is at %.1f deg, bin %d):" % (d * 1e3, ph, jmid))
        print("      phi (deg)   " + " ".join("%7.1f" % (0.5 * (edges_phi[i] + edges_phi[i + 1])) for i in range(nb)))
        print("      ref incoh   " + " ".join("%7.3g" % x for x in ri_))
        print("      ref coh     " + " ".join("%7.3g" % x for x in rc_))
        for f in fs_:
            print("      fsdiff-dir  " + " ".join("%7.3g" % x for x in f))
        def ratio(p):
            return p[jmid] / np.nanmin(p), int(np.nanargmin(p))
        rr = [ratio(ri_), ratio(rc_)] + [ratio(f) for f in fs_]
        print("      perpendicular / dimmest: ref incoherent %.2f (%.1f dB, dimmest bin %d), ref coherent %.2f "
              "(%.1f dB, bin %d), fsdiff %s (%s dB, dimmest bins %s)"
              % (rr[0][0], 10 * np.log10(rr[0][0]), rr[0][1], rr[1][0], 10 * np.log10(rr[1][0]), rr[1][1],
                 pm([x[0] for x in rr[2:]]), pm([10 * np.log10(x[0]) for x in rr[2:]]), [x[1] for x in rr[2:]]))
        out_c.append({"d_m": d, "phi_mid_deg": ph, "ref_incoherent": ri_.tolist(), "ref_coherent": rc_.tolist(),
                      "fsdiff_minus_direct": [f.tolist() for f in fs_]})
    res["angular"] = out_c
    if args.json:
        with open(args.json, "w") as f:
            json.dump(res, f, indent=1, default=float)
    return 0


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0],
                                 formatter_class=argparse.RawDescriptionHelpFormatter,
                                 epilog="\n\n".join(__doc__.split("\n\n")[1:]))
    sp = ap.add_subparsers(dest="cmd", required=True)
    sp.add_parser("selftest", help="check the integrator against closed forms and brute force")
    for name in ("map", "energy"):
        p = sp.add_parser(name, help={"map": "reference maps on the wall plane's 256 x 256 cells",
                                      "energy": "power through the slit vs power on the wall"}[name])
        p.add_argument("--aperture", choices=("thin", "projected"), default="projected",
                       help="thin: the 1 mm slit in a thin screen at z = 0; projected (default): "
                       "the opening the 1 mm thick screen leaves for rays from the spot "
                       "(0.9057 mm wide), what fsdiff's geometry transmits")
        p.add_argument("--thickness", type=float, default=THICKNESS,
                       help="screen thickness for --aperture projected, m (default 1e-3, the scene's)")
        if name == "map":
            p.add_argument("--out", required=True, help="output .npz")
            p.add_argument("--sub", type=int, default=3, help="sub x sub points per cell (default 3)")
            p.add_argument("--rows-per-batch", type=int, default=4)
        else:
            p.add_argument("--half", type=float, default=1.0, help="half size of the wall region, m")
            p.add_argument("--step", type=float, default=0.004, help="grid step, m")
    p = sp.add_parser("compare", help="compare fsdiff renders of the `wall` plane with a reference map")
    p.add_argument("--ref", required=True, help=".npz written by `map`")
    p.add_argument("--direct", nargs="+", help="the direct light, subtracted: renders with --max-depth 0 "
                   "and the same --seed and --spp as each render (then the straight-through rays are "
                   "the same rays and the difference is exactly the scattered light), one per render "
                   "in the same order, or one for all")
    p.add_argument("renders", nargs="+", help="fsdiff EXRs of the `wall` plane (e.g. two seeds)")
    p.add_argument("--edge", type=int, default=7, help="image edge for the profile (default 7, a bottom edge)")
    p.add_argument("--half-len", type=float, default=0.02, help="half length along the edge averaged, m")
    p.add_argument("--bin", type=float, default=0.008, help="bin width across, m")
    p.add_argument("--inside", type=float, default=0.032, help="profile reaches this far inside, m")
    p.add_argument("--outside", type=float, default=0.152, help="and this far outside, m")
    p.add_argument("--image-halfwidth", type=float, default=0.004,
                   help="cells within this distance of the image of the slit's centre line count as the image, m")
    p.add_argument("--distances", type=float, nargs="+", default=[0.02, 0.05, 0.1])
    p.add_argument("--angle-bins", type=int, default=10, help="bins over the folded polar angle 0..30 deg")
    p.add_argument("--json", help="write the numbers as JSON")
    args = ap.parse_args(argv)
    need_numpy()
    return {"selftest": cmd_selftest, "map": cmd_map, "energy": cmd_energy, "compare": cmd_compare}[args.cmd](args)


if __name__ == "__main__":
    sys.exit(main())
