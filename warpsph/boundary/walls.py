"""Wall geometry for the ghost-particle boundary (SCHEME.md eqs 16–17), host side.

A wall is a polyline with the fluid on its LEFT (walk the fluid domain's boundary
counter-clockwise). It is fixed, translates with a prescribed velocity, or takes its vertices
and vertex velocities from a callable ``motion(t) -> (points, velocities)`` (the structure).
Some of its segments may be *absorbing*: a far-field boundary of water at rest that lets
the acoustic waves out instead of reflecting them (``fluxes.far_field_pair``), for a tank
that stands for unbounded water. The water flows out through them at the Riemann star
velocity and no particle is removed: they suit runs of a few acoustic transits (the
elastic wedge's rows move about 1 mm out in 2.5 ms; docs/scheme.md).

At set-up every polyline is cut into *pieces* at its sharp concave corners (turning towards
the fluid by more than ``corner_angle``); each cut is a *corner*. A fluid particle gets one
mirror ghost per piece (across the nearest point of that piece) and one double-mirror ghost
per corner it is close to (``ghosts.py``). Convex vertices and gentle bends stay inside a
piece. At a convex vertex the nearest-point mirror is continuous (radial); at a gentle
concave bend it jumps from one segment's mirror to the next as the particle crosses the
bisector, by up to 4 d sin(θ/2) for a turn θ.
"""

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
import warp as wp

Motion = Callable[[float], tuple[np.ndarray, np.ndarray]]


@wp.struct
class WallGeometry:
    """The walls on the device (``WallSet.geometry``, read by ``ghosts.py``): per piece its
    first vertex, segment count, closedness and box (padded by the reach of a ghost); per
    corner its three vertices (before, at, after) and the box of the points within reach of
    both its lines; per piece the corners at its first and last vertex (−1 at an open end,
    ``ghosts.py``); the vertices' positions and velocities; per ghost kind (index kind +
    n_corners, ``ghosts.py``) 1 where it is absorbing (a piece of absorbing segments, or a
    corner next to one)."""

    piece_first: wp.array(dtype=int)
    piece_nseg: wp.array(dtype=int)
    piece_closed: wp.array(dtype=int)
    piece_lo: wp.array(dtype=wp.vec3)
    piece_hi: wp.array(dtype=wp.vec3)
    n_pieces: int
    corner: wp.array(dtype=wp.vec3i)
    corner_lo: wp.array(dtype=wp.vec3)
    corner_hi: wp.array(dtype=wp.vec3)
    n_corners: int
    piece_corner: wp.array(dtype=wp.vec2i)
    vert_x: wp.array(dtype=wp.vec3)
    vert_v: wp.array(dtype=wp.vec3)
    kind_absorbing: wp.array(dtype=int)


@dataclass
class Wall:
    """A polyline wall. ``points`` (n, 2); fluid on the left of the direction of travel.
    ``absorbing``: the indices of its segments (k from point k to k + 1; negative from the
    end) that are far-field boundaries, not walls; they must make whole pieces (be cut from
    the others by concave corners)."""

    points: np.ndarray
    velocity: tuple[float, float] = (0.0, 0.0)
    motion: Motion | None = None
    closed: bool = False
    name: str = "wall"
    absorbing: tuple[int, ...] = ()

    def __post_init__(self):
        self.points = np.asarray(self.points, dtype=float)
        if self.points.ndim != 2 or self.points.shape[1] != 2 or len(self.points) < 2:
            raise ValueError(
                f"wall {self.name!r}: points must be (n >= 2, 2), got {self.points.shape}"
            )
        seg = np.diff(self._ring(self.points), axis=0)
        lengths = np.linalg.norm(seg, axis=1)
        if np.any(lengths <= 1e-12 * max(1.0, np.abs(self.points).max())):
            k = int(np.argmin(lengths))
            raise ValueError(
                f"wall {self.name!r}: degenerate segment {k} of length {lengths[k]:.3g}"
            )
        bad = [k for k in self.absorbing if not -len(seg) <= k < len(seg)]
        if bad:
            raise ValueError(
                f"wall {self.name!r}: absorbing segment {bad[0]} out of its {len(seg)} segments"
            )

    def absorbing_mask(self) -> np.ndarray:
        """Per segment, whether it is absorbing."""
        mask = np.zeros(len(self._ring(self.points)) - 1, dtype=bool)
        mask[list(self.absorbing)] = True
        return mask

    def _ring(self, p: np.ndarray) -> np.ndarray:
        return np.vstack([p, p[:1]]) if self.closed else p

    def state(self, t: float) -> tuple[np.ndarray, np.ndarray]:
        """Vertex positions and velocities (n, 2) at time t."""
        if self.motion is not None:
            pts, vel = self.motion(t)
            return np.asarray(pts, float), np.asarray(vel, float)
        v = np.broadcast_to(np.asarray(self.velocity, float), self.points.shape)
        return self.points + v * t, v.copy()


def turning(p_prev: np.ndarray, p: np.ndarray, p_next: np.ndarray) -> float:
    """Signed turning angle at p (radians); > 0 turns left, i.e. towards the fluid (concave)."""
    a = p - p_prev
    b = p_next - p
    return float(np.arctan2(a[0] * b[1] - a[1] * b[0], a @ b))


def piece_is_absorbing(wall: Wall, seg_absorbing: np.ndarray) -> bool:
    """Whether a piece of ``wall`` with segments ``seg_absorbing`` (absorbing or not) is
    absorbing: all or none of them must be."""
    if seg_absorbing.any() and not seg_absorbing.all():
        raise ValueError(
            f"wall {wall.name!r}: absorbing segments {list(wall.absorbing)} share a piece with "
            "reflecting ones; cut them apart at a concave corner"
        )
    return bool(seg_absorbing.any())


def corner_boxes(x: np.ndarray, corners: np.ndarray, r: float) -> tuple[np.ndarray, np.ndarray]:
    """Per corner (vertices before, at, after) the box around the parallelogram of the
    points closer than r to both its lines: x − c = α t1 + β t2 with |d2| = |α t1·n2| < r,
    |d1| = |β t2·n1| < r (t, n: the lines' directions and left normals), padded by 0.1 % for
    float32; unbounded for nearly straight corners."""
    a, c, b = x[corners[:, 0]], x[corners[:, 1]], x[corners[:, 2]]
    t1 = (c - a) / np.linalg.norm(c - a, axis=1, keepdims=True)
    t2 = (b - c) / np.linalg.norm(b - c, axis=1, keepdims=True)
    cross = np.abs(t1[:, 0] * t2[:, 1] - t1[:, 1] * t2[:, 0])  # |t2·n1| = |t1·n2|
    half = r * (np.abs(t1) + np.abs(t2)) / np.maximum(cross, 1e-6)[:, None] * 1.001
    half[:, 2] = 1.001 * r
    return c - half, c + half


class WallSet:
    """All walls of a scene, cut into pieces and corners, mirrored on the device."""

    def __init__(self, walls: list[Wall], reach: float, device, corner_angle_deg: float = 30.0):
        self.walls = walls
        self.reach = reach  # the farthest a particle with ghosts can be (piece boxes' margin)
        self.max_speed = 0.0  # the largest vertex speed at the last update
        self.device = device
        limit = np.radians(corner_angle_deg)
        vert_index: list[np.ndarray] = []  # per wall: indices of its vertices in the global array
        piece_first, piece_nseg, piece_closed, corners = [], [], [], []
        piece_absorbing, corner_pieces = [], []
        n_vert = 0
        for w in walls:
            seg_absorbing = w.absorbing_mask()
            first_piece = len(piece_first)
            n = len(w.points)
            ring = list(range(n))
            cut = []
            for k in range(n):
                if not w.closed and k in (0, n - 1):
                    continue
                if turning(w.points[k - 1], w.points[k], w.points[(k + 1) % n]) > limit:
                    cut.append(k)
            if w.closed and not cut:
                order = ring
                piece_first.append(n_vert)
                piece_nseg.append(n)
                piece_closed.append(1)
                piece_absorbing.append(piece_is_absorbing(w, seg_absorbing))
            else:
                if w.closed:  # unroll from the first corner, closing vertex repeated
                    order = ring[cut[0] :] + ring[: cut[0] + 1]
                    cuts = [order.index(c) for c in cut[1:]] + [len(order) - 1]
                    cuts = [0, *cuts]
                else:
                    order = ring
                    cuts = [0, *cut, n - 1]
                for a, b in zip(cuts[:-1], cuts[1:], strict=True):
                    piece_first.append(n_vert + a)
                    piece_nseg.append(b - a)
                    piece_closed.append(0)
                    piece_absorbing.append(piece_is_absorbing(w, seg_absorbing[order[a:b]]))
                inner = cuts[1:-1] + ([len(order) - 1] if w.closed else [])
                n_own = len(cuts) - 1
                for q, c in enumerate(inner):
                    nxt = 1 if (w.closed and c == len(order) - 1) else c + 1
                    corners.append((n_vert + c - 1, n_vert + c, n_vert + nxt))
                    corner_pieces.append((first_piece + q, first_piece + (q + 1) % n_own))
            vert_index.append(np.asarray(order))
            n_vert += len(order)
        self._vert_index = vert_index
        self.n_vertices = n_vert
        self.n_pieces = len(piece_first)
        self.n_corners = len(corners)
        self._piece_first = np.asarray(piece_first, np.int32)
        self._piece_nseg = np.asarray(piece_nseg, np.int32)
        self._piece_closed = np.asarray(piece_closed, np.int32)
        self.piece_first = wp.array(self._piece_first, dtype=int, device=device)
        self.piece_nseg = wp.array(self._piece_nseg, dtype=int, device=device)
        self.piece_closed = wp.array(self._piece_closed, dtype=int, device=device)
        c = np.asarray(corners, np.int32).reshape(-1, 3)
        self._corners = c  # host copy: the corner boxes follow the walls at every update
        self.corner = wp.array(
            c if len(c) else np.zeros((1, 3), np.int32), dtype=wp.vec3i, device=device
        )
        ends = np.full((max(self.n_pieces, 1), 2), -1, np.int32)  # corner q: end of a, start of b
        for q, (a, b) in enumerate(corner_pieces):
            ends[a, 1] = q
            ends[b, 0] = q
        self.piece_corner = wp.array(ends, dtype=wp.vec2i, device=device)
        self.vert_x = wp.zeros(max(n_vert, 1), dtype=wp.vec3, device=device)
        self.vert_v = wp.zeros(max(n_vert, 1), dtype=wp.vec3, device=device)
        self.piece_lo = wp.zeros(max(self.n_pieces, 1), dtype=wp.vec3, device=device)
        self.piece_hi = wp.zeros(max(self.n_pieces, 1), dtype=wp.vec3, device=device)
        self.corner_lo = wp.zeros(max(self.n_corners, 1), dtype=wp.vec3, device=device)
        self.corner_hi = wp.zeros(max(self.n_corners, 1), dtype=wp.vec3, device=device)
        # per ghost kind, index kind + n_corners: corner q (kind −1 − q) then the pieces
        absorbing_pieces = np.asarray(piece_absorbing, bool)
        at_corner = [absorbing_pieces[list(pq)].any() for pq in corner_pieces]
        self._absorbing_vertices = np.concatenate(
            [idx for idx, a in zip(self._piece_vertices(), absorbing_pieces, strict=True) if a]
            or [np.zeros(0, int)]
        )
        kinds = np.asarray([*at_corner[::-1], *absorbing_pieces], np.int32)
        self.absorbing = bool(kinds.any())
        self.kind_absorbing = wp.array(
            kinds if len(kinds) else np.zeros(1, np.int32), dtype=int, device=device
        )
        self.geometry = WallGeometry()
        for name in ("piece_first", "piece_nseg", "piece_closed", "piece_lo", "piece_hi",
                     "n_pieces", "corner", "corner_lo", "corner_hi", "n_corners", "piece_corner",
                     "vert_x", "vert_v", "kind_absorbing"):
            setattr(self.geometry, name, getattr(self, name))
        self.moving = any(w.motion is not None or any(w.velocity) for w in walls)
        self._placed = False
        self.update(0.0)

    def vertices(self, t: float) -> tuple[np.ndarray, np.ndarray]:
        """Global vertex positions and velocities (n_vertices, 3) at time t."""
        x = np.zeros((self.n_vertices, 3))
        v = np.zeros((self.n_vertices, 3))
        start = 0
        for w, idx in zip(self.walls, self._vert_index, strict=True):
            p, u = w.state(t)
            x[start : start + len(idx), :2] = p[idx]
            v[start : start + len(idx), :2] = u[idx]
            start += len(idx)
        return x, v

    def update(self, t: float) -> None:
        """Move the walls to time t (a small host-to-device copy; nothing if fixed)."""
        if self._placed and not self.moving:
            return
        self._placed = True
        if self.n_vertices == 0:
            return
        x, v = self.vertices(t)
        moving = np.linalg.norm(v[self._absorbing_vertices], axis=1) > 0.0
        if moving.any():
            k = int(self._absorbing_vertices[np.argmax(moving)])
            ends = np.cumsum([len(idx) for idx in self._vert_index])
            wall = self.walls[int(np.searchsorted(ends, k, side="right"))]
            raise ValueError(
                f"wall {wall.name!r}: its absorbing segments stand for water at rest, but a "
                f"vertex of theirs moves at {v[k, :2].tolist()} m/s at t = {t:g} s"
            )
        self.vert_x.assign(x.astype(np.float32))
        self.vert_v.assign(v.astype(np.float32))
        self.max_speed = float(np.linalg.norm(v, axis=1).max())
        lo = np.zeros((self.n_pieces, 3))
        hi = np.zeros((self.n_pieces, 3))
        r = self.reach
        for k, idx in enumerate(self._piece_vertices()):
            seg = x[idx]
            lo[k] = seg.min(axis=0) - r
            hi[k] = seg.max(axis=0) + r
        self.piece_lo.assign(lo.astype(np.float32))
        self.piece_hi.assign(hi.astype(np.float32))
        if self.n_corners:
            lo, hi = corner_boxes(x, self._corners, r)
            self.corner_lo.assign(lo.astype(np.float32))
            self.corner_hi.assign(hi.astype(np.float32))

    def _piece_vertices(self) -> list[np.ndarray]:
        """Per piece, the global indices of its vertices."""
        return [
            np.arange(f, f + ns + (0 if closed else 1))
            for f, ns, closed in zip(
                self._piece_first, self._piece_nseg, self._piece_closed, strict=True
            )
        ]

    def _piece_segments(self) -> list[np.ndarray]:
        """Per piece, its segments as pairs of global vertex indices (m, 2)."""
        out = []
        for idx, closed in zip(self._piece_vertices(), self._piece_closed, strict=True):
            ends = np.roll(idx, -1) if closed else idx[1:]
            out.append(np.stack([idx[: len(ends)], ends], 1))
        return out

    def _wet_segments(self, points: np.ndarray, t: float, tol: float):
        """Vertex positions (n, 2) at t and, per piece, which of its segments have both
        ends within ``tol`` of ``points`` (k, 2)."""
        x = self.vertices(t)[0][:, :2]
        pts = np.asarray(points, float)
        on = np.linalg.norm(x[:, None, :] - pts[None, :, :], axis=2).min(axis=1) <= tol
        return x, on, [on[seg].all(axis=1) for seg in self._piece_segments()]

    def kinds_at(self, points: np.ndarray, t: float, tol: float) -> np.ndarray:
        """Mask (n_corners + n_pieces,) over the ghost kinds, indexed kind + n_corners
        (``ghosts.py``: corner q is kind −1 − q, piece p kind p): 1 for the pieces with a
        segment whose two ends lie within ``tol`` of ``points`` (k, 2) at time t, and for
        the corners there (the walls a structure's wet surface makes, for
        ``track_wall_reaction``)."""
        _, on, wet = self._wet_segments(points, t, tol)
        mask = np.zeros(self.n_corners + self.n_pieces, dtype=np.int32)
        if self.n_corners:
            mask[: self.n_corners] = on[self._corners[::-1, 1]]  # kind −1 − q at n_c − 1 − q
        mask[self.n_corners :] = [int(w.any()) for w in wet]
        return mask

    def dry_segments(self, points: np.ndarray, t: float, tol: float) -> np.ndarray:
        """The other segments (m, 2, 2) at time t of the pieces that ``kinds_at`` marks: the
        rigid wall a wet surface shares a piece with (the wedge's frame, the wall above the
        gate's clamp), whose push the reaction load must leave out."""
        x, _, wet = self._wet_segments(points, t, tol)
        dry = [seg[~w] for seg, w in zip(self._piece_segments(), wet, strict=True) if w.any()]
        idx = np.concatenate(dry) if dry else np.zeros((0, 2), int)
        return x[idx]
