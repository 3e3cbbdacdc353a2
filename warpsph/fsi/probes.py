"""Pressure sampling at points (SCHEME.md eq 18): the mean pressure of the N fluid particles
nearest to each point within a distance r,

    P(x_k) = (1/N) Σ_{i=1..N} P_i,

or, as an option, the kernel-weighted (Shepard) mean Σ W_ik P_i / Σ W_ik over the particles
within r. Points with no particle within r read 0 (dry).

Points on a wall come with the wall's normals. Only the particles on the normal's side
count (a face of a thin plate does not read the water on its other face), and a point is
wet only where the water, completed by its mirror images across the walls (the ghosts that
``ghosts.py`` would make of those particles now), fills at least half of the kernel's
support:

    C_k = Σ_i ω_i (W(x_i − x_k) + Σ_G W(x_G(i) − x_k)) ≥ 1/2,

the level set of C on which a flat free surface lies (half the support full), so that the
wet face ends where the water's free surface meets the wall. On a straight wall the one
mirror doubles the water's sum; at a concave corner the mirrors across both walls and the
corner's double mirror complete it, so that a wet corner (a wedge's keel, where the water
alone fills 100° of 360° in the half model) is wet however the particles lie there.
Elsewhere the point is dry and reads 0: the N nearest particles of a point up to r = 2h
beyond the contact line are the water's edge, and their pressure read there would spread
the load over face the water does not touch (in a wedge entry the spray root's peak, 2h
beyond the wetted length). The fill sums the particles within 6h of the point whatever
r (``FILL_REACH``: the source of a ghost within 2h of the point lies within 2h + 2e of it,
e < 2h the point's distance from the ghost's wall). The probes keep their own hash grid of
the fluid particles, built at each sampling, so that a sample depends only on the current
positions (a restarted run samples exactly as the uninterrupted one). On several
MPI ranks every rank samples, the same, from the particles of all ranks near the points
(``Domain.particles_near``).
"""

import numpy as np
import warp as wp

from warpsph.boundary.ghosts import candidate_ghost
from warpsph.boundary.walls import WallGeometry
from warpsph.sph.dimension import storage3
from warpsph.sph.kernels import SUPPORT, kernel_w

MAX_NEAREST = 16
WET_FILL = wp.constant(0.5)  # the wall point is wet where C_k reaches this (see above)
FILL_REACH = 3.0 * SUPPORT  # × h: the farthest source of a ghost within 2h of the point
vec_nearest = wp.types.vector(length=MAX_NEAREST, dtype=float)
WEIGHTINGS = {"nearest": 0, "kernel": 1}


@wp.func
def mirrored_w(xi: wp.vec3, xk: wp.vec3, walls: WallGeometry, h: float, sigma: float) -> float:
    """Σ_G W(x_G − x_k) over the ghosts of a particle at x_i (its mirrors closer than the
    support 2h to their wall, as ``make_ghosts`` makes them)."""
    w = float(0.0)
    for c in range(walls.n_pieces + walls.n_corners):
        take, kind, d, xg, vg, n1, n2 = candidate_ghost(xi, wp.vec3(), c, 2.0 * h, 0, walls)
        if take == 1:
            w += kernel_w(wp.length(xg - xk), h, sigma)
    return w


@wp.kernel
def sample_pressure(
    grid: wp.uint64,
    x: wp.array(dtype=wp.vec3),
    p: wp.array(dtype=float),
    omega: wp.array(dtype=float),
    points: wp.array(dtype=wp.vec3),
    normals: wp.array(dtype=wp.vec3),
    on_wall: int,
    walls: WallGeometry,
    radius: float,
    reach: float,
    n_nearest: int,
    weighting: int,
    h: float,
    sigma: float,
    out: wp.array(dtype=float),
    count: wp.array(dtype=int),
):
    k = wp.tid()
    xk = points[k]
    dist = vec_nearest()
    pres = vec_nearest()
    for a in range(MAX_NEAREST):
        dist[a] = 1.0e30
    found = int(0)
    wsum = float(0.0)
    psum = float(0.0)
    fill = float(0.0)
    query = wp.hash_grid_query(grid, xk, reach)
    j = int(0)
    while wp.hash_grid_query_next(query, j):
        r = wp.length(x[j] - xk)
        if on_wall == 1:
            if wp.dot(x[j] - xk, normals[k]) < 0.0:
                continue
            fill += omega[j] * (kernel_w(r, h, sigma) + mirrored_w(x[j], xk, walls, h, sigma))
        if r >= radius:
            continue
        found += 1
        if weighting == 1:
            w = kernel_w(r, h, sigma)
            wsum += w
            psum += w * p[j]
        elif r < dist[n_nearest - 1]:
            # insertion into the sorted list of the n_nearest closest
            a = n_nearest - 1
            while a > 0 and dist[a - 1] > r:
                dist[a] = dist[a - 1]
                pres[a] = pres[a - 1]
                a -= 1
            dist[a] = r
            pres[a] = p[j]
    value = float(0.0)
    if weighting == 1:
        if wsum > 0.0:
            value = psum / wsum
    else:
        m = wp.min(found, n_nearest)
        for a in range(m):
            value += pres[a]
        if m > 0:
            value = value / float(m)
    if on_wall == 1 and fill < WET_FILL:
        value = 0.0
    out[k] = value
    count[k] = found


class PressureProbes:
    """Pressure at fixed or moving points, sampled from the fluid of ``sim``."""

    def __init__(
        self, sim, n_nearest: int = 8, radius: float | None = None, weighting: str = "nearest"
    ):
        if not 1 <= n_nearest <= MAX_NEAREST:
            raise ValueError(f"n_nearest must be in [1, {MAX_NEAREST}], got {n_nearest}")
        if weighting not in WEIGHTINGS:
            raise ValueError(f"weighting must be one of {sorted(WEIGHTINGS)}, got {weighting!r}")
        self.sim = sim
        self.n_nearest = n_nearest
        self.radius = 2.0 * sim.h if radius is None else radius
        self.weighting = WEIGHTINGS[weighting]
        self._n = 0
        dims = (128, 128, 1) if sim.cfg.dim == 2 else (64, 64, 64)
        self._grid = wp.HashGrid(*dims, device=sim.device)

    def _buffers(self, n: int) -> None:
        if n != self._n:
            dev = self.sim.device
            self._points = wp.zeros(n, dtype=wp.vec3, device=dev)
            self._normals = wp.zeros(n, dtype=wp.vec3, device=dev)
            self._out = wp.zeros(n, dtype=float, device=dev)
            self._count = wp.zeros(n, dtype=int, device=dev)
            self._n = n

    def sample(self, points: np.ndarray, normals: np.ndarray | None = None) -> np.ndarray:
        """Pressures (k,) at points (k, 2|3); points on a wall come with its ``normals``
        (k, 2|3) into the water, and read the particles on that side where the face is wet
        (see the module docstring). Also sets ``self.counts`` (the particles that counted)."""
        pts = storage3(points)
        self._buffers(len(pts))
        self._points.assign(pts)
        if normals is not None:
            self._normals.assign(storage3(normals))
        s = self.sim
        x, p, omega = s.p.x, s.p.p, s.p.omega
        reach = max(self.radius, FILL_REACH * s.h if normals is not None else 0.0)
        if s.domain is not None:
            x, p, omega = s.domain.particles_near(pts, reach, ("x", "p", "omega"))
        self._grid.build(x, reach)
        wp.launch(
            sample_pressure,
            dim=len(pts),
            device=s.device,
            inputs=[
                self._grid.id,
                x,
                p,
                omega,
                self._points,
                self._normals,
                int(normals is not None),
                s.walls.geometry,
                self.radius,
                reach,
                self.n_nearest,
                self.weighting,
                s.h,
                s.scheme.sigma,
                self._out,
                self._count,
            ],
        )
        self.counts = self._count.numpy()
        return self._out.numpy().astype(float)
