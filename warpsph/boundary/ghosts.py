"""Ghost particles (SCHEME.md eqs 16–17): mirror images of the fluid particles near walls.

For fluid particle i and each wall piece (``walls.py``) closer than the support 2h, the
ghost is the mirror image across the nearest point x_p of the piece, with unit normal n
(the segment normal, or the direction from a convex vertex to the particle):

    x_G = x_i − 2 d n,  d = (x_i − x_p)·n,    R = I − 2 n nᵀ
    V_G = R V_i + 2 (V_p·n) n   ⇔   V_G,n = 2 V_p,n − V_i,n,  V_G,t = V_i,t

V_p is the wall velocity at x_p. The ghosts of an absorbing piece (a far-field boundary,
``walls.py``) copy the velocity, V_G = V_i: an even extension of ρ and v for the
gradients (∂/∂n ≈ 0 there); the fluxes give them the far field's state
(``fluxes.far_field_pair``). Near a concave corner between two pieces (lines 1, 2 through
the corner c, the water's angle Θ between them) a particle within Θ' = min(Θ, π − Θ/2) of a
line has its mirror across that whole line, also where its nearest point on the piece is c,
and a third ghost is the double mirror x_G = c + R₂R₁(x_i − c), kept where it lies behind
both lines and farther than Θ' from each (``image_reach``): the images fill the rest of the
kernel's support round c once for any Θ in [π/2, π). Ghosts carry the source particle's volume,
density and pressure; kernels read those through ``src`` and map vector and tensor fields of
the source with R (∇φ_G = R ∇φ_i, B_G = R B_i Rᵀ).

Ghosts are made once per RK4 step, for the particles closer to a wall than the reach of the
step's neighbour lists (2h plus their skin, ``simulation.py``), in two passes (count, scan,
write) so that their order is deterministic; each records its piece or corner, and at the
later stages ``move_ghosts`` recomputes the same mirrors at the current positions, parks
those that would not be made now, and reports how far the others moved and whether a ghost
is missing (the caller then builds ghosts and lists again). Where the lists are built at
every stage, so are the ghosts (reach 2h).
"""

import functools
from typing import Any

import warp as wp

from warpsph.boundary.walls import WallGeometry, WallSet
from warpsph.engine.launch import LIGHT, Launcher
from warpsph.engine.particles import Fluid
from warpsph.engine.reductions import BlockMaxima
from warpsph.sph.dimension import matrix, narrow

wp.set_module_options({"enable_backward": False})

FAR = wp.constant(1.0e6)  # m: where a ghost without a mirror goes (move_ghosts)


@functools.cache
def ghost_arrays(dim: int) -> type:
    """The struct of the ghosts in dimension ``dim``, as the kernels read them. Points are
    numbered fluid particles first, then ghost g as point n_fluid + g; ``points`` holds them
    at the current stage (the ghosts that do not count parked far away), ``points0`` where
    the lists were built. Per fluid particle i its ghosts' number ``count[i]`` and the first
    ``start[i]``; per ghost (of ``capacity``) its velocity, source particle, kind (piece p
    ≥ 0, corner q as −1 − q) and reflection R (d × d)."""

    class GhostArrays:
        n_fluid: int
        capacity: int
        count: wp.array(dtype=int)
        start: wp.array(dtype=int)
        points: wp.array(dtype=wp.vec3)
        points0: wp.array(dtype=wp.vec3)
        v: wp.array(dtype=wp.vec3)
        src: wp.array(dtype=int)
        kind: wp.array(dtype=int)
        refl: wp.array(dtype=matrix(dim))

    GhostArrays.__name__ = GhostArrays.__qualname__ = f"GhostArrays{dim}d"
    return wp.struct(GhostArrays)


@wp.func
def left_normal(a: wp.vec3, b: wp.vec3) -> wp.vec3:
    t = wp.normalize(b - a)
    return wp.vec3(-t[1], t[0], 0.0)


@wp.func
def reflection(n: wp.vec3) -> wp.mat33:
    return wp.identity(3, dtype=float) - 2.0 * wp.outer(n, n)


@wp.func
def mirror_map(n1: wp.vec3, n2: wp.vec3) -> wp.mat33:
    """R = R₂R₁ of a ghost mirrored across n1, then n2 (n2 = 0 for a single mirror: R₂ = I).
    Made only for the ghosts kept: the matrices of every candidate cost as much as the
    search itself."""
    return reflection(n2) * reflection(n1)


@wp.func
def piece_vertex(first: int, nseg: int, closed: int, k: int) -> int:
    if closed == 1:
        return first + (k % nseg)
    return first + k


@wp.func
def corner_arms(cv: wp.vec3i, vert_x: wp.array(dtype=wp.vec3)):
    """The unit vectors from the corner cv (vertices before, at, after) along its two
    pieces."""
    c = vert_x[cv[1]]
    return wp.normalize(vert_x[cv[0]] - c), wp.normalize(vert_x[cv[2]] - c)


@wp.func
def image_reach(u1: wp.vec3, u2: wp.vec3) -> float:
    """cos Θ' of the concave corner of arms u1, u2 (``corner_arms``): a particle at an angle
    up to Θ' = min(Θ, π − Θ/2) from one of its lines has its mirror across that whole line,
    and the corner's double mirror fills what lies farther than Θ' from both, so that the
    water's images fill the rest of the kernel's support around the corner once, whatever
    the water's angle Θ in (π/2, π) (``corner_ghost``). The mirrors of the particles within
    π/2 of a line (their nearest point on its piece) and the double mirror behind both lines
    do that only where Θ = π/2: at Θ = 2π/3 (a 30° wedge's keel) they leave a π/6 sector
    empty and fill another twice. 2 (no extension, the double mirror where it is behind
    both lines) where Θ ≤ π/2."""
    theta = wp.acos(wp.clamp(wp.dot(u1, u2), -1.0, 1.0))
    if theta <= 0.5 * wp.pi:
        return 2.0
    return wp.cos(wp.min(theta, wp.pi - 0.5 * theta))


@wp.func
def nearest_on_piece(
    x: wp.vec3,
    first: int,
    nseg: int,
    closed: int,
    ends: wp.vec2i,
    corner: wp.array(dtype=wp.vec3i),
    vert_x: wp.array(dtype=wp.vec3),
    vert_v: wp.array(dtype=wp.vec3),
):
    """Mirror data of x across piece: (ok, normal n, signed distance d, wall velocity V_p).
    ``ends``: the corners at the piece's first and last vertex (−1 at an open end)."""
    best = float(1.0e30)
    best_s = int(-1)
    best_t = float(0.0)
    for s in range(nseg):
        a = vert_x[piece_vertex(first, nseg, closed, s)]
        b = vert_x[piece_vertex(first, nseg, closed, s + 1)]
        ab = b - a
        t = wp.clamp(wp.dot(x - a, ab) / wp.dot(ab, ab), 0.0, 1.0)
        q = a + t * ab
        d2 = wp.length_sq(x - q)
        if d2 < best:
            best = d2
            best_s = s
            best_t = t
    ia = piece_vertex(first, nseg, closed, best_s)
    ib = piece_vertex(first, nseg, closed, best_s + 1)
    a = vert_x[ia]
    b = vert_x[ib]
    n = left_normal(a, b)
    ok = int(1)
    d = wp.dot(x - a, n)
    vp = (1.0 - best_t) * vert_v[ia] + best_t * vert_v[ib]
    if best_t <= 0.0 or best_t >= 1.0:
        # nearest point is a vertex: an open end gives no ghost, a corner's end the mirror
        # across its segment's line within the corner's reach (``image_reach``), an inner
        # vertex a radial one on the side of its two segments' normals
        k = best_s
        if best_t >= 1.0:
            k = best_s + 1
        iv = piece_vertex(first, nseg, closed, k)
        c = vert_x[iv]
        r = x - c
        vp = vert_v[iv]
        at_corner = int(-1)
        along = b - a
        if closed == 0 and k == 0:
            at_corner = ends[0]
        if closed == 0 and k == nseg:
            at_corner = ends[1]
            along = a - b
        extended = int(0)
        if at_corner >= 0 and d > 0.0:
            u1, u2 = corner_arms(corner[at_corner], vert_x)
            reach = image_reach(u1, u2) * wp.length(r)
            if wp.dot(r, wp.normalize(along)) >= reach:
                extended = 1
        if extended == 0:
            d = wp.length(r)
            if d > 0.0:
                n = r / d
        if closed == 0 and (k == 0 or k == nseg):
            ok = extended
        else:
            k_prev = k - 1
            if closed == 1:
                k_prev = k + nseg - 1
            a_prev = vert_x[piece_vertex(first, nseg, closed, k_prev)]
            b_next = vert_x[piece_vertex(first, nseg, closed, k + 1)]
            if wp.dot(r, left_normal(a_prev, c) + left_normal(c, b_next)) <= 0.0:
                ok = 0
    return ok, n, d, vp


@wp.func
def piece_ghost(
    xi: wp.vec3,
    vi: wp.vec3,
    p: int,
    walls: WallGeometry,
):
    """(d, |d|, x_G, V_G, n) of the mirror of particle (x_i, V_i) across piece p, at the
    distance d along the normal n; d ≤ 0 where there is none (behind the piece, nearest to
    an open end, or nearest to a corner's end and beyond the corner's reach)."""
    ok, n, d, vp = nearest_on_piece(
        xi, walls.piece_first[p], walls.piece_nseg[p], walls.piece_closed[p],
        walls.piece_corner[p], walls.corner, walls.vert_x, walls.vert_v,
    )
    near = wp.abs(d)
    if ok == 0:
        d = -1.0
    return d, near, xi - 2.0 * d * n, reflection(n) * vi + 2.0 * wp.dot(vp, n) * n, n


@wp.func
def in_box(x: wp.vec3, lo: wp.vec3, hi: wp.vec3) -> bool:
    return x[0] >= lo[0] and x[1] >= lo[1] and x[0] <= hi[0] and x[1] <= hi[1]


@wp.func
def corner_ghost(
    xi: wp.vec3,
    vi: wp.vec3,
    cv: wp.vec3i,
    vert_x: wp.array(dtype=wp.vec3),
    vert_v: wp.array(dtype=wp.vec3),
):
    """(max(d1, d2), max(|d1|, |d2|), x_G, V_G, n1, n2) of the double mirror of particle
    (x_i, V_i) at the corner cv, d1 and d2 its distances to the two lines of normals n1, n2;
    the first is −1 where it is behind either line, or the image is not behind both or lies
    within the corner's reach of a line, where that line's mirror fills (``image_reach``)."""
    c = vert_x[cv[1]]
    n1 = left_normal(vert_x[cv[0]], c)
    n2 = left_normal(c, vert_x[cv[2]])
    d1 = wp.dot(xi - c, n1)
    d2 = wp.dot(xi - c, n2)
    x1 = xi - 2.0 * d1 * n1
    xg = x1 - 2.0 * wp.dot(x1 - c, n2) * n2
    vc = vert_v[cv[1]]
    v1 = reflection(n1) * vi + 2.0 * wp.dot(vc, n1) * n1
    d = wp.max(d1, d2)
    if d1 <= 0.0 or d2 <= 0.0 or wp.dot(xg - c, n1) >= 0.0 or wp.dot(xg - c, n2) >= 0.0:
        d = -1.0
    u1, u2 = corner_arms(cv, vert_x)
    reach = image_reach(u1, u2) * wp.length(xg - c)
    if wp.dot(xg - c, u1) >= reach or wp.dot(xg - c, u2) >= reach:
        d = -1.0
    near = wp.max(wp.abs(d1), wp.abs(d2))
    return d, near, xg, reflection(n2) * v1 + 2.0 * wp.dot(vc, n2) * n2, n1, n2


@wp.func
def ghost_of_kind(xi: wp.vec3, vi: wp.vec3, kind: int, walls: WallGeometry):
    """(d, |d|, x_G, V_G, n1, n2) of particle (x_i, V_i)'s mirror of ``kind``: across piece
    p = kind ≥ 0 (``piece_ghost``, n2 = 0), or double at corner q = −1 − kind
    (``corner_ghost``); V_G = V_i where the kind is absorbing."""
    d = float(0.0)
    near = float(0.0)
    xg = wp.vec3()
    vg = wp.vec3()
    n1 = wp.vec3()
    n2 = wp.vec3()
    if kind >= 0:
        d, near, xg, vg, n1 = piece_ghost(xi, vi, kind, walls)
    else:
        d, near, xg, vg, n1, n2 = corner_ghost(xi, vi, walls.corner[-1 - kind], walls.vert_x,
                                               walls.vert_v)
    if walls.kind_absorbing[kind + walls.n_corners] == 1:
        vg = vi  # absorbing: the velocity copied, not mirrored
    return d, near, xg, vg, n1, n2


@wp.func
def store_ghost(
    ghosts: Any,
    g: int,
    src: int,
    kind: int,
    xg: wp.vec3,
    vg: wp.vec3,
    r: wp.mat33,
):
    """Ghost g: position, velocity, source, kind and R (narrowed to the ghosts' dimension)."""
    ghosts.points[ghosts.n_fluid + g] = xg
    ghosts.v[g] = vg
    ghosts.src[g] = src
    ghosts.kind[g] = kind
    ghosts.refl[g] = narrow(r, ghosts.refl.dtype(0.0))


@wp.func
def candidate_ghost(
    xi: wp.vec3,
    vi: wp.vec3,
    c: int,
    reach: float,
    kept: int,
    walls: WallGeometry,
):
    """(take, kind, d, x_G, V_G, n1, n2) for candidate c of particle (x_i, V_i): piece c, or
    corner c − n_pieces (outside its box: not taken); R = mirror_map(n1, n2). Taken
    where the mirror exists closer than ``reach``, or with ``kept`` = 1 where the particle is
    within reach of the wall at all."""
    d = float(-1.0)
    near = float(1.0e30)
    kind = c
    xg = xi
    vg = vi
    n1 = wp.vec3()
    n2 = wp.vec3()
    lo = wp.vec3()
    hi = wp.vec3()
    if c < walls.n_pieces:
        lo = walls.piece_lo[c]
        hi = walls.piece_hi[c]
    else:
        q = c - walls.n_pieces
        kind = -1 - q
        lo = walls.corner_lo[q]
        hi = walls.corner_hi[q]
    if in_box(xi, lo, hi):
        d, near, xg, vg, n1, n2 = ghost_of_kind(xi, vi, kind, walls)
    take = int(0)
    if (d > 0.0 and d < reach) or (kept == 1 and near < reach):
        take = 1
    return take, kind, d, xg, vg, n1, n2


@wp.func
def counting(xg: wp.vec3, xi: wp.vec3, d: float, support: float) -> wp.vec3:
    """Where a ghost at distance d from its wall goes: its mirror x_G where it counts
    (0 < d < 2h, as ``make_ghosts`` without ``kept`` would make it), else far away."""
    if d <= 0.0 or d >= support:
        return xi + wp.vec3(FAR, FAR, FAR)
    return xg


@wp.kernel
def make_ghosts(
    offset: int,
    write: int,
    fluid: Fluid,
    reach: float,
    kept: int,
    support: float,
    walls: WallGeometry,
    ghosts: Any,
):
    """write = 0: count the ghosts of particle i closer than ``reach`` to their wall;
    write = 1: write them from start[i] on, with their kind (piece p ≥ 0, corner q as −1 − q)
    and R in the ghosts' dimension. With ``kept`` = 1 (lists kept over the step's stages)
    also the mirrors that do not exist yet but may at a later stage (the particle within
    reach of the wall's line but behind it, or nearest to an open end), and those of
    particles 2h or more from the wall. ``points0`` gets every point where it is (the
    neighbour lists are built from it), ``points`` only the ghosts that count now, the
    others parked far away (``counting``)."""
    i = wp.tid() + offset
    xi = fluid.x[i]
    vi = fluid.v[i]
    k = int(0)
    if write == 1:
        ghosts.points0[i] = xi
        ghosts.points[i] = xi
    for c in range(walls.n_pieces + walls.n_corners):
        take, kind, d, xg, vg, n1, n2 = candidate_ghost(xi, vi, c, reach, kept, walls)
        if take == 1:
            if write == 1 and ghosts.start[i] + k < ghosts.capacity:
                ghosts.points0[ghosts.n_fluid + ghosts.start[i] + k] = xg
                store_ghost(ghosts, ghosts.start[i] + k, i, kind, counting(xg, xi, d, support),
                            vg, mirror_map(n1, n2))
            k += 1
    if write == 0:
        ghosts.count[i] = k


@wp.func
def ghosts_now(
    xi: wp.vec3,
    vi: wp.vec3,
    support: float,
    walls: WallGeometry,
) -> int:
    """How many ghosts ``make_ghosts`` would make for particle (x_i, V_i) now (reach 2h)."""
    k = int(0)
    for c in range(walls.n_pieces + walls.n_corners):
        take, kind, d, xg, vg, n1, n2 = candidate_ghost(xi, vi, c, support, 0, walls)
        k += take
    return k


@wp.kernel
def move_ghosts(
    offset: int,
    fluid: Fluid,
    support: float,
    walls: WallGeometry,
    ghosts: Any,
    moved: wp.array(dtype=wp.vec3),
):
    """The ghosts made by ``make_ghosts`` moved with their particle i and their walls: the
    same mirrors at the current positions. A ghost that ``make_ghosts`` would not make now
    (its mirror does not exist, or its particle is 2h or more from the wall) goes far away,
    out of every pair: so the ghosts that count are those of ghosts made at every stage, also
    where a deep mirror would reach through a thin wall to the water beyond it.

    moved[i]: how far particle i and (the farthest of) its counting ghosts are from where
    the lists were built (``points0``), and 1 where ``make_ghosts`` would now make a ghost
    that is not among them (else 0): the lists are built again where these exceed what the
    skin covers (``Ghosts.move``)."""
    i = wp.tid() + offset
    xi = fluid.x[i]
    vi = fluid.v[i]
    ghosts.points[i] = xi
    far = float(0.0)
    counted = int(0)
    for k in range(ghosts.count[i]):
        g = ghosts.start[i] + k
        kind = ghosts.kind[g]
        d, near, xg, vg, n1, n2 = ghost_of_kind(xi, vi, kind, walls)
        if d > 0.0 and d < support:
            counted += 1
            far = wp.max(far, wp.length(xg - ghosts.points0[ghosts.n_fluid + g]))
        store_ghost(ghosts, g, i, kind, counting(xg, xi, d, support), vg, mirror_map(n1, n2))
    missing = float(0.0)
    if ghosts_now(xi, vi, support, walls) > counted:
        missing = 1.0
    moved[i] = wp.vec3(wp.length(xi - ghosts.points0[i]), far, missing)


wp.overload(make_ghosts, {"ghosts": ghost_arrays(2)})
wp.overload(move_ghosts, {"ghosts": ghost_arrays(2)})


class Ghosts:
    """The ghosts of n fluid particles in dimension ``dim`` (``arrays``, ``ghost_arrays``):
    made for a step or a stage, moved with the later stages, their buffers grown where more
    are made than they hold."""

    def __init__(self, n: int, dim: int, device, launcher: Launcher):
        self.dim = dim
        self.device = device
        self.launcher = launcher
        self.arrays = ghost_arrays(dim)()
        self.resize(n, max(64, n // 4))

    def resize(self, n: int, capacity: int | None = None) -> None:
        """Buffers for the ghosts of n fluid particles (room for ``capacity`` ghosts,
        default the current), none made yet (a rank's particles change with its halo,
        ``warpsph.parallel.domain``)."""
        self.n = n
        self.arrays.n_fluid = n
        # per particle and their exclusive scan, one more entry (0) for the total
        self.arrays.count = wp.zeros(n + 1, dtype=int, device=self.device)
        self.arrays.start = wp.zeros(n + 1, dtype=int, device=self.device)
        self.n_ghosts = 0
        self._grow(self.arrays.capacity if capacity is None else capacity)
        self._moved = wp.zeros(n, dtype=wp.vec3, device=self.device)  # see move_ghosts
        self._maxima = BlockMaxima(n, self.device, self.launcher)

    def _grow(self, capacity: int) -> None:
        a, dev = self.arrays, self.device
        a.capacity = capacity
        a.points = wp.zeros(self.n + capacity, dtype=wp.vec3, device=dev)
        a.points0 = wp.zeros(self.n + capacity, dtype=wp.vec3, device=dev)
        a.v = wp.zeros(capacity, dtype=wp.vec3, device=dev)
        a.src = wp.zeros(capacity, dtype=int, device=dev)
        a.kind = wp.zeros(capacity, dtype=int, device=dev)
        a.refl = wp.zeros(capacity, dtype=matrix(self.dim), device=dev)

    def make(self, fluid: Fluid, walls: WallSet, reach: float, kept: int, support: float) -> None:
        """The ghosts of every fluid particle closer to the walls (at their last update) than
        ``reach``; with ``kept`` = 1 those for the later stages too (``make_ghosts``)."""

        def launch(write: int) -> None:
            self.launcher.gather(
                make_ghosts,
                self.n,
                [write, fluid, reach, kept, support, walls.geometry, self.arrays],
                grain=LIGHT,
            )

        launch(0)
        with self.launcher.timed("ghost_scan"):
            wp.utils.array_scan(self.arrays.count, self.arrays.start, inclusive=False)
            self.n_ghosts = int(self.arrays.start[self.n :].numpy()[0])
        if self.n_ghosts > self.arrays.capacity:
            self._grow(int(1.3 * self.n_ghosts) + 64)
        launch(1)

    def move(self, fluid: Fluid, walls: WallSet, support: float, reach: float) -> bool:
        """The ghosts of the last ``make`` moved with their particles and walls; True where
        lists built within ``reach`` still hold every pair and ghost of this stage: no ghost
        missing, and particles and ghosts moved so little that no pair came within the
        ``support`` 2h from beyond the reach (twice the particles' or their sum with the
        ghosts' displacement within the skin, reach − 2h)."""
        self.launcher.gather(
            move_ghosts, self.n, [fluid, support, walls.geometry, self.arrays, self._moved],
            grain=LIGHT,
        )
        fluid_moved, ghost_moved, missing = self._maxima.vec3(self._moved)
        return missing == 0.0 and fluid_moved + max(fluid_moved, ghost_moved) < reach - support
