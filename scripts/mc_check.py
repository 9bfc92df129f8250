#!/usr/bin/python3
"""Independent Monte Carlo check of one contact's overlap and "upstream" gap volumes.

Reads a shell structure OBJ (one element per connected component, components in base-face
order) and its base mesh OBJ, picks the two elements of one contact, and estimates without
any of voussoir's code:

  * overlap  vol(S_i ∩ S_j) for two readings of each element:
      hull   S = convex hull of the element's vertices, as a halfspace representation whose
             facets are found by brute force over vertex triples in exact rational arithmetic
             (OBJ decimals are read as exact fractions) -- what a convex-element evaluator
             such as voussoir computes;
      mesh   S = the solid bounded by the element's OBJ faces, point membership by the
             generalized winding number (|w| >= 1/2) of its fan-triangulated faces -- the
             solid the file actually describes, also when it is not convex;
  * gap      the "upstream" hexahedron: on the upper and lower cap of each element, the cap
             vertices nearest to the base edge's two end points (caps = the element faces most
             aligned with +/- the base face normal of element i); its volume by Monte Carlo of
             the winding number of the hexahedron's surface (quads fan-triangulated), and by
             the divergence theorem.

Points are drawn uniformly (seeded) in a box that provably contains the quantity: the
bounding box of the hull intersection (from its vertices, enumerated over plane triples) or
of the hexahedron. Each estimate comes with a 99% Wilson score interval, sampling in
batches until the interval's half-width is below --rel-target of the estimate or
--max-samples is reached. Volumes are also given relative to the mean element volume V̄
(from voussoir's JSON when given, else the mean exact hull volume computed here).

With --exact, the hull-reading overlap is also computed exactly (rational vertex enumeration
of the two halfspace systems, then the exact hull volume of the result).

Diagnostics per element: hull and mesh volumes and whether every OBJ face lies on the hull
(if not, the element is not convex and the two readings differ).

Usage:
  scripts/mc_check.py --structure S.obj --base-mesh T.obj --json voussoir.json --contact E
  scripts/mc_check.py --structure S.obj --base-mesh T.obj --elements I J [--json J.json]
Options: --seed (default 1), --rel-target (0.01), --batch (1e6), --max-samples (8e6),
         --exact, --mean-volume (compute V̄ here even when --json gives one).
Element indices are 0-based base-face indices; E is voussoir's base edge index (looked up
in the JSON's contacts). Exit status 0; a line "DISAGREES" is printed when voussoir's value
lies outside the 99% interval of the matching (hull) reading.
"""
import argparse
import json
import math
import sys
from fractions import Fraction

import numpy as np

Z99 = 2.5758293035489004  # two-sided 99% normal quantile


# ---------------------------------------------------------------- input ------------------
def read_obj(path):
    """Vertices (exact Fractions and floats) and polygon faces (0-based) of an OBJ file."""
    vex, faces = [], []
    with open(path) as fh:
        for line in fh:
            t = line.split()
            if not t:
                continue
            if t[0] == "v":
                vex.append(tuple(Fraction(x) for x in t[1:4]))
            elif t[0] == "f":
                idx = []
                for tok in t[1:]:
                    k = int(tok.split("/")[0])
                    idx.append(k - 1 if k > 0 else len(vex) + k)
                faces.append(idx)
    vf = np.array([[float(x) for x in v] for v in vex])
    return vex, vf, faces


def components(nv, faces):
    """Connected components (through shared vertices) as lists of faces, in order of first face."""
    parent = list(range(nv))

    def find(a):
        while parent[a] != a:
            parent[a] = parent[parent[a]]
            a = parent[a]
        return a

    for f in faces:
        for v in f[1:]:
            ra, rb = find(f[0]), find(v)
            if ra != rb:
                parent[ra] = rb
    order, out = {}, []
    for f in faces:
        r = find(f[0])
        if r not in order:
            order[r] = len(out)
            out.append([])
        out[order[r]].append(f)
    return out


def newell(P):
    P = np.asarray(P, float)
    return np.cross(P, np.roll(P, -1, axis=0)).sum(axis=0)


# ------------------------------------------------------- exact convex hull ----------------
def _sub(a, b):
    return (a[0] - b[0], a[1] - b[1], a[2] - b[2])


def _cross(a, b):
    return (a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0])


def _dot(a, b):
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]


def exact_hull(P):
    """Facets of conv(P), P exact 3-tuples: list of (n, d, on) with n·x <= d for all of P and
    'on' the indices of the points on the facet. Brute force over triples (small P)."""
    m, facets = len(P), {}
    for a in range(m):
        for b in range(a + 1, m):
            for c in range(b + 1, m):
                n = _cross(_sub(P[b], P[a]), _sub(P[c], P[a]))
                if n == (0, 0, 0):
                    continue
                d = _dot(n, P[a])
                s = [_dot(n, p) - d for p in P]
                if max(s) <= 0:
                    pass
                elif min(s) >= 0:
                    n, d, s = (-n[0], -n[1], -n[2]), -d, [-x for x in s]
                else:
                    continue
                on = tuple(i for i, x in enumerate(s) if x == 0)
                if on not in facets:
                    facets[on] = (n, d)
    return [(n, d, on) for on, (n, d) in facets.items()]


def exact_hull_volume(P, facets=None):
    facets = exact_hull(P) if facets is None else facets
    m = len(P)
    c = tuple(sum(p[k] for p in P) / m for k in range(3))
    vol = Fraction(0)
    for n, _, on in facets:
        Q = [P[i] for i in on]
        qc = np.array([float(sum(q[k] for q in Q) / len(Q)) for k in range(3)])
        nf = np.array([float(x) for x in n])
        nf /= np.linalg.norm(nf)
        Qf = np.array([[float(x) for x in q] for q in Q]) - qc
        u = Qf[0] / np.linalg.norm(Qf[0])
        w = np.cross(nf, u)
        order = np.argsort(np.arctan2(Qf @ w, Qf @ u))  # convex facet: angular order is exact
        Q = [Q[i] for i in order]
        for k in range(1, len(Q) - 1):
            vol += _dot(_sub(Q[0], c), _cross(_sub(Q[k], c), _sub(Q[k + 1], c))) / 6
    return vol


def float_planes(facets):
    """Unit normals and offsets (float) of exact facets."""
    N, D = [], []
    for n, d, _ in facets:
        L = math.sqrt(float(_dot(n, n)))
        N.append([float(x) / L for x in n])
        D.append(float(d) / L)
    return np.array(N), np.array(D)


# ------------------------------------------------------------ elements --------------------
class Element:
    def __init__(self, index, faces, vex, vf):
        self.index = index
        self.faces = faces
        ids = sorted({v for f in faces for v in f})
        self.ids = ids
        self.P_exact = [vex[v] for v in ids]
        self.P = vf[ids]
        self.centroid = self.P.mean(axis=0)
        self.facets = exact_hull(self.P_exact)
        self.N, self.D = float_planes(self.facets)
        self.hull_volume = float(exact_hull_volume(self.P_exact, self.facets))
        # outward-oriented fan triangles of the OBJ faces
        tris = []
        for f in faces:
            Q = vf[f]
            if np.dot(newell(Q), Q.mean(axis=0) - self.centroid) < 0:
                f = f[::-1]
            for k in range(1, len(f) - 1):
                tris.append([vf[f[0]], vf[f[k]], vf[f[k + 1]]])
        self.tris = np.array(tris)
        t = self.tris - self.centroid
        self.mesh_volume = float(np.einsum("ij,ij->i", t[:, 0], np.cross(t[:, 1], t[:, 2])).sum() / 6)
        # convexity: how far do vertices lie outside the planes of the OBJ faces?
        scale = np.linalg.norm(self.P.max(axis=0) - self.P.min(axis=0))
        worst = 0.0
        for f in faces:
            Q = vf[f]
            n = newell(Q)
            n /= np.linalg.norm(n)
            if np.dot(n, Q.mean(axis=0) - self.centroid) < 0:
                n = -n
            worst = max(worst, float((self.P @ n - Q.mean(axis=0) @ n).max()))
        self.face_excursion = worst
        self.diameter = float(scale)

    def in_hull(self, X, eps=0.0):
        return (X @ self.N.T <= self.D + eps).all(axis=1)

    def winding(self, X):
        return winding_numbers(X, self.tris)

    def describe(self):
        convex = self.face_excursion <= 1e-5 * self.diameter
        return ("element %d: %d vertices, %d faces, hull volume %.9g, mesh volume %.9g "
                "(mesh/hull - 1 = %+.3g); max vertex distance outside an OBJ face plane %.3g "
                "(%.3g%% of diameter) -> %s" % (
                    self.index, len(self.ids), len(self.faces), self.hull_volume,
                    self.mesh_volume, self.mesh_volume / self.hull_volume - 1,
                    self.face_excursion, 100 * self.face_excursion / self.diameter,
                    "convex" if convex else "NOT CONVEX (OBJ faces are not its hull's faces)"))


def winding_numbers(X, tris, chunk=200000):
    """Generalized winding number of closed triangle surface 'tris' (T,3,3) at points X (M,3)."""
    out = np.empty(len(X))
    for s in range(0, len(X), chunk):
        x = X[s:s + chunk, None, None, :]
        v = tris[None, :, :, :] - x  # (m, T, 3, 3)
        a, b, c = v[:, :, 0], v[:, :, 1], v[:, :, 2]
        la, lb, lc = (np.linalg.norm(a, axis=-1), np.linalg.norm(b, axis=-1),
                      np.linalg.norm(c, axis=-1))
        num = np.einsum("mti,mti->mt", a, np.cross(b, c))
        den = (la * lb * lc + np.einsum("mti,mti->mt", a, b) * lc +
               np.einsum("mti,mti->mt", a, c) * lb + np.einsum("mti,mti->mt", b, c) * la)
        out[s:s + chunk] = (2 * np.arctan2(num, den)).sum(axis=1) / (4 * np.pi)
    return out


# ---------------------------------------------------------- statistics --------------------
def wilson(k, n, z=Z99):
    if n == 0:
        return 0.0, 0.0, 1.0
    p = k / n
    den = 1 + z * z / n
    centre = (p + z * z / (2 * n)) / den
    half = z * math.sqrt(p * (1 - p) / n + z * z / (4 * n * n)) / den
    return p, max(0.0, centre - half), min(1.0, centre + half)


def mc_volume(box_lo, box_hi, indicator, rng, rel_target, batch, max_samples):
    """Volume of {x in box : indicator(x)} by uniform sampling, in batches until the 99% Wilson
    interval's half-width is below rel_target of the estimate (or max_samples).
    Returns (estimate, lo, hi, hits, samples)."""
    box_vol = float(np.prod(box_hi - box_lo))
    hits = n = 0
    while n < max_samples:
        X = rng.uniform(box_lo, box_hi, size=(min(batch, max_samples - n), 3))
        hits += int(np.count_nonzero(indicator(X)))
        n += len(X)
        p, lo, hi = wilson(hits, n)
        if hits > 0 and (hi - lo) / 2 <= rel_target * p:
            break
    p, lo, hi = wilson(hits, n)
    return p * box_vol, lo * box_vol, hi * box_vol, hits, n


def mc_mean(box_lo, box_hi, f, rng, samples, batch):
    """Integral of f over the box (mean estimator with a normal 99% interval)."""
    box_vol = float(np.prod(box_hi - box_lo))
    s = s2 = 0.0
    n = 0
    while n < samples:
        y = f(rng.uniform(box_lo, box_hi, size=(min(batch, samples - n), 3)))
        s += y.sum()
        s2 += (y * y).sum()
        n += len(y)
    m = s / n
    sd = math.sqrt(max(s2 / n - m * m, 0) / n)
    return m * box_vol, (m - Z99 * sd) * box_vol, (m + Z99 * sd) * box_vol, n


# -------------------------------------------------------- intersection ---------------------
def intersection_vertices(N, D, eps):
    """Vertices of {x : N x <= D} by enumeration over plane triples (float)."""
    pts = []
    m = len(N)
    for a in range(m):
        for b in range(a + 1, m):
            for c in range(b + 1, m):
                A = N[[a, b, c]]
                if abs(np.linalg.det(A)) < 1e-12:
                    continue
                x = np.linalg.solve(A, D[[a, b, c]])
                if (N @ x <= D + eps).all():
                    pts.append(x)
    return np.array(pts)


def exact_intersection_volume(ei, ej):
    """Exact vol(conv(Pi) ∩ conv(Pj)) by rational vertex enumeration."""
    planes = [(n, d) for n, d, _ in ei.facets] + [(n, d) for n, d, _ in ej.facets]
    pts = set()
    m = len(planes)
    for a in range(m):
        for b in range(a + 1, m):
            for c in range(b + 1, m):
                (n1, d1), (n2, d2), (n3, d3) = planes[a], planes[b], planes[c]
                det = _dot(n1, _cross(n2, n3))
                if det == 0:
                    continue
                # Cramer: x = (d1 (n2×n3) + d2 (n3×n1) + d3 (n1×n2)) / det
                c23, c31, c12 = _cross(n2, n3), _cross(n3, n1), _cross(n1, n2)
                x = tuple((d1 * c23[k] + d2 * c31[k] + d3 * c12[k]) / det for k in range(3))
                if all(_dot(n, x) <= d for n, d in planes):
                    pts.add(x)
    pts = list(pts)
    if len(pts) < 4:
        return Fraction(0), len(pts)
    facets = exact_hull(pts)
    if not facets:  # all coplanar
        return Fraction(0), len(pts)
    return exact_hull_volume(pts, facets), len(pts)


# ------------------------------------------------------------- the gap ---------------------
def shared_edge(face_i, face_j):
    ei = {frozenset((face_i[k], face_i[(k + 1) % len(face_i)])) for k in range(len(face_i))}
    ej = {frozenset((face_j[k], face_j[(k + 1) % len(face_j)])) for k in range(len(face_j))}
    common = ei & ej
    if len(common) != 1:
        raise SystemExit("base faces share %d edges (need exactly one)" % len(common))
    a, b = tuple(next(iter(common)))
    for k in range(len(face_i)):  # orient as in face i
        if face_i[k] == b and face_i[(k + 1) % len(face_i)] == a:
            a, b = b, a
    return a, b


def caps(el, vf, up):
    align = [np.dot(newell(vf[f]), up) / np.linalg.norm(newell(vf[f])) for f in el.faces]
    return el.faces[int(np.argmax(align))], el.faces[int(np.argmin(align))]


def hexahedron(ei, ej, vf, base_v, base_face_i, pa, pb):
    up = newell(base_v[base_face_i])
    ui, li = caps(ei, vf, up)
    uj, lj = caps(ej, vf, up)

    def near(cap, p):
        Q = vf[cap]
        return Q[np.argmin(((Q - p) ** 2).sum(axis=1))]

    U = [near(ui, pa), near(ui, pb), near(uj, pb), near(uj, pa)]
    L = [near(li, pa), near(li, pb), near(lj, pb), near(lj, pa)]
    quads = [[U[k], U[k - 1], L[k - 1], L[k]] for k in (1, 2, 3)]
    quads += [[U[0], U[3], L[3], L[0]], [U[0], U[1], U[2], U[3]], [L[3], L[2], L[1], L[0]]]
    tris = []
    for q in quads:
        tris += [[q[3], q[0], q[1]], [q[3], q[1], q[2]]]
    tris = np.array(tris)
    o = tris[0, 0]
    t = tris - o
    signed = float(np.einsum("ij,ij->i", t[:, 0], np.cross(t[:, 1], t[:, 2])).sum() / 6)
    return tris, np.array(U + L), signed


# ---------------------------------------------------------------- main ---------------------
def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--structure", required=True)
    ap.add_argument("--base-mesh", required=True)
    ap.add_argument("--json", help="voussoir evaluate --json output (for its values and V̄)")
    g = ap.add_mutually_exclusive_group(required=True)
    g.add_argument("--contact", type=int, metavar="BASE_EDGE")
    g.add_argument("--elements", type=int, nargs=2, metavar=("I", "J"))
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--rel-target", type=float, default=0.01)
    ap.add_argument("--batch", type=int, default=1000000)
    ap.add_argument("--max-samples", type=int, default=8000000)
    ap.add_argument("--exact", action="store_true", help="also exact rational hull-intersection volume")
    ap.add_argument("--mean-volume", action="store_true", help="compute V̄ here (mean exact hull volume)")
    a = ap.parse_args()
    rng = np.random.default_rng(a.seed)

    vex, vf, faces = read_obj(a.structure)
    _, bv, bfaces = read_obj(a.base_mesh)
    comps = components(len(vex), faces)
    if len(comps) != len(bfaces):
        raise SystemExit("%d components but %d base faces" % (len(comps), len(bfaces)))
    vj = json.load(open(a.json)) if a.json else None

    if a.contact is not None:
        if not vj:
            raise SystemExit("--contact needs --json (to map the base edge to its elements)")
        hit = [c for c in vj["contacts"] if c["base_edge"] == a.contact]
        if not hit:
            raise SystemExit("no contact with base edge %d in %s" % (a.contact, a.json))
        contact = hit[0]
        i, j = contact["elements"]
    else:
        i, j = a.elements
        contact = None
        if vj:
            hit = [c for c in vj["contacts"] if sorted(c["elements"]) == sorted([i, j])]
            contact = hit[0] if hit else None

    # component k <-> base face k: check by centroids
    bcent = np.array([bv[f].mean(axis=0) for f in bfaces])
    for k in (i, j):
        ids = sorted({v for f in comps[k] for v in f})
        c = vf[ids].mean(axis=0)
        nearest = int(np.argmin(((bcent - c) ** 2).sum(axis=1)))
        print("component %d: vertex centroid %.3g from base face %d's centroid; nearest base face %d%s"
              % (k, np.linalg.norm(c - bcent[k]), k, nearest, "" if nearest == k else "  <-- MISMATCH"))
    ei, ej = Element(i, comps[i], vex, vf), Element(j, comps[j], vex, vf)
    print(ei.describe())
    print(ej.describe())

    if vj and not a.mean_volume:
        vbar, vsrc = vj["mean_element_volume"], "voussoir JSON"
    else:
        hv = [float(exact_hull_volume([vex[v] for v in sorted({v for f in c for v in f})])) for c in comps]
        vbar, vsrc = float(np.mean(hv)), "mean exact hull volume (computed here)"
    print("V̄ = %.10g (%s)" % (vbar, vsrc))
    if contact:
        print("voussoir: base edge %d, elements %s: O = %.6g (vol %.6g), G = %.6g (vol %.6g), C = %.6g°"
              % (contact["base_edge"], contact["elements"], contact["O"], contact["O"] * vbar,
                 contact["G"], contact["G"] * vbar, contact["C_deg"]))

    # ---- overlap
    scale = max(ei.diameter, ej.diameter)
    N = np.vstack([ei.N, ej.N])
    D = np.concatenate([ei.D, ej.D])
    V = intersection_vertices(N, D, 1e-12 * scale)
    ov = None
    if len(V) < 4 or np.any(np.ptp(V, axis=0) <= 0):
        print("overlap: hull intersection has no interior (%d vertices found)" % len(V))
    else:
        pad = 1e-9 * scale
        lo, hi = V.min(axis=0) - pad, V.max(axis=0) + pad
        both_hull = lambda X: ei.in_hull(X) & ej.in_hull(X)

        def both_mesh(X):
            m = both_hull(X)  # a closed surface's winding number vanishes outside its hull
            r = np.zeros(len(X), bool)
            if m.any():
                Y = X[m]
                r[m] = (np.abs(ei.winding(Y)) >= 0.5) & (np.abs(ej.winding(Y)) >= 0.5)
            return r

        box = float(np.prod(hi - lo))
        ov = {"hull": mc_volume(lo, hi, both_hull, rng, a.rel_target, a.batch, a.max_samples),
              "mesh": mc_volume(lo, hi, both_mesh, rng, a.rel_target, a.batch, a.max_samples)}
        print("overlap Monte Carlo, uniform in the hull-intersection bounding box (volume %.4g):" % box)
        for k, label in (("hull", "convex hulls (what a convex-element evaluator computes)"),
                         ("mesh", "solids bounded by the OBJ faces (winding number)")):
            est, l, h, hits, n = ov[k]
            print("  %-4s vol = %.6g  99%% CI [%.6g, %.6g]   /V̄ = %.6g [%.6g, %.6g]   (%d of %d samples) -- %s"
                  % (k, est, l, h, est / vbar, l / vbar, h / vbar, hits, n, label))
    if a.exact:
        ex, nv = exact_intersection_volume(ei, ej)
        print("overlap exact (rational, hulls): vol = %.10g  /V̄ = %.10g  (%d vertices)"
              % (float(ex), float(ex) / vbar, nv))

    # ---- upstream gap hexahedron
    pa_i, pb_i = shared_edge(bfaces[i], bfaces[j])
    tris, corners, signed = hexahedron(ei, ej, vf, bv, bfaces[i], bv[pa_i], bv[pb_i])
    lo, hi = corners.min(axis=0), corners.max(axis=0)
    if np.any(hi - lo <= 0):
        print("gap hexahedron: degenerate")
    else:
        inside = lambda X: np.abs(winding_numbers(X, tris)) >= 0.5
        est, l, h, hits, n = mc_volume(lo, hi, inside, rng, a.rel_target, a.batch, a.max_samples)
        ws, wl, wh, wn = mc_mean(lo, hi, lambda X: winding_numbers(X, tris), rng, min(n, 2000000), a.batch)
        print("gap hexahedron (base edge vertices %d-%d): divergence-theorem volume |∫w| = %.6g (/V̄ %.6g)"
              % (pa_i + 1, pb_i + 1, abs(signed), abs(signed) / vbar))
        print("  Monte Carlo ∫w dV = %.6g  99%% CI [%.6g, %.6g]  (%d samples; signed, as the formula)"
              % (ws, wl, wh, wn))
        print("  Monte Carlo vol{|w|>=1/2} = %.6g  99%% CI [%.6g, %.6g]   /V̄ = %.6g [%.6g, %.6g]   (%d samples)"
              % (est, l, h, est / vbar, l / vbar, h / vbar, n))
        if abs(abs(signed) - est) > max(h - est, est - l) * 1.5:
            print("  note: the hexahedron is self-intersecting (twisted): its signed volume cancels")
        print("  (upstream rule: this gap counts only when the overlap is empty)")

    if contact and ov:
        est, l, h, hits, _ = ov["hull"]
        v = contact["O"] * vbar
        ok = l <= v <= h or (hits == 0 and v <= h)
        print("voussoir overlap %.6g is %s the 99%% interval of the hull reading" % (v, "inside" if ok else "OUTSIDE"))
        if not ok:
            print("DISAGREES")


if __name__ == "__main__":
    sys.exit(main())
