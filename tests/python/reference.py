"""An independent float64 ray/sphere reference for the Python tests.

Plain numpy in double precision from the same float32 inputs: it shares no
code or formula with the kernel (the classic quadratic, solved in double).
"""
import numpy as np


def nearest_hits(centers, radii, origins, directions, tnear=0.0, tfar=np.inf):
    """Nearest root t in [tnear, tfar] of every ray against every sphere.

    Returns (t, sphere, normal, ambiguous, condition): t (M,) float64 (inf
    on a miss), sphere (M,) int (-1 on a miss), normal (M, 3) float64 (NaN on
    a miss), a mask of rays whose answer a float kernel may fairly get
    otherwise (a grazing ray, a root near tnear or tfar, two spheres nearly
    tied), and how much the hit's t amplifies errors in the inputs:
    r / sqrt(disc / a), large near a tangent (1 for a miss).
    """
    c = np.asarray(centers, np.float64)
    r = np.asarray(radii, np.float64)
    o = np.asarray(origins, np.float64)
    d = np.asarray(directions, np.float64)
    m = len(o)
    tn = np.broadcast_to(np.asarray(tnear, np.float64), (m,))[:, None]
    tf = np.broadcast_to(np.asarray(tfar, np.float64), (m,))[:, None]
    f = o[:, None, :] - c[None, :, :]  # (M, N, 3)
    a = np.einsum("mk,mk->m", d, d)[:, None]
    b = np.einsum("mnk,mk->mn", f, d)
    ff = np.einsum("mnk,mnk->mn", f, f)
    disc = b * b - a * (ff - r[None, :] ** 2)
    root = np.sqrt(np.maximum(disc, 0.0))
    t0 = (-b - root) / a
    t1 = (-b + root) / a
    hit = disc >= 0.0
    t0_ok = hit & (t0 >= tn) & (t0 <= tf)
    t1_ok = hit & (t1 >= tn) & (t1 <= tf)
    t_sphere = np.where(t0_ok, t0, np.where(t1_ok, t1, np.inf))
    sphere = np.argmin(t_sphere, axis=1)
    t = t_sphere[np.arange(m), sphere]
    sphere = np.where(np.isfinite(t), sphere, -1)

    # The ray's length scale in units of t: how far its origin is from the
    # sphere, plus the radius, over |d|.
    scale = (np.sqrt(ff) + r[None, :]) / np.sqrt(a)
    eps = 1e-4 * scale
    grazing = np.abs(disc) <= 1e-4 * a * r[None, :] ** 2
    near_bound = hit & (
        (np.abs(t0 - tn) <= eps) | (np.abs(t0 - tf) <= eps) | (np.abs(t1 - tn) <= eps) | (np.abs(t1 - tf) <= eps)
    )
    ambiguous = (grazing | near_bound).any(axis=1)
    ordered = np.sort(t_sphere, axis=1)
    if t_sphere.shape[1] > 1:
        tie_scale = np.take_along_axis(scale, np.argsort(t_sphere, axis=1), axis=1)[:, 0]
        with np.errstate(invalid="ignore"):
            gap = ordered[:, 1] - ordered[:, 0]
        ambiguous |= np.isfinite(ordered[:, 0]) & (gap <= 1e-4 * tie_scale)

    normal = np.full((m, 3), np.nan)
    hits = sphere >= 0
    p = o[hits] + t[hits, None] * d[hits]
    normal[hits] = (p - c[sphere[hits]]) / r[sphere[hits], None]
    condition = np.ones(m)
    k = sphere[hits]
    rows = np.nonzero(hits)[0]
    condition[hits] = r[k] / np.sqrt(disc[rows, k] / a[rows, 0])
    return t, sphere, normal, ambiguous, condition


def length_scale(centers, radii, origins, directions, sphere):
    """(|o - c| + r) / |d| of each ray's hit sphere (1 for a miss)."""
    c = np.asarray(centers, np.float64)[np.maximum(sphere, 0)]
    r = np.asarray(radii, np.float64)[np.maximum(sphere, 0)]
    o = np.asarray(origins, np.float64)
    d = np.asarray(directions, np.float64)
    s = (np.linalg.norm(o - c, axis=1) + r) / np.linalg.norm(d, axis=1)
    return np.where(sphere >= 0, s, 1.0)
