"""Fluid–structure coupling (SCHEME.md "Coupling"; eq 18), staggered as in the seed paper.

Per coupled step of size Δt (the fluid's CFL step; with ``fluid_steps`` = m > 1, as the
paper allows, m of them, one structural step spanning m fluid steps):

1. the pressure at each wet-surface point of the structure is sampled from the fluid
   (``probes.PressureProbes``: mean of the N nearest particles, eq 18, of those on the
   fluid side of the surface's normal there, 0 where the surface is dry) and handed to the
   structure, which turns it into consistent nodal loads. With ``load="reaction"``
   (beyond the paper) the load is instead the force the fluid exerted on the wet surface's
   walls over the previous (fluid) step, the reaction of the ghost pairs' momentum fluxes
   (``Simulation.track_wall_reaction``), turned into pressures at the wet points
   (``reaction_pressure``): what the structure receives is then exactly what the fluid
   felt, to the one step's lag. The two differ where the particles' pressures next to the
   wall are not its push: an over-pressured first row, a spray root (docs/scheme.md, Known
   limits);
2. the structure advances over [t, t + Δt] with ``structure_substeps`` substeps (the
   paper's subdivision for the structure), and the fluid advances one RK4 step over the
   same interval, or m equal ones (more where its CFL step shrinks by over 2 % within the
   span, ``SPAN_MARGIN``). The wall that the ghosts mirror is the wet surface, linear in
   time over the step:
   - ``mode="parallel"`` (the paper's): the two advance at the same time, the structure in
     its own thread overlapping the Warp kernels; the fluid sees the wall extrapolated
     from the state at t with its velocity, S(t) + (τ − t) V(t);
   - ``mode="serial"``: the structure first, then the fluid sees the wall interpolated
     between S(t) and S(t + Δt);
   - ``mode="implicit"`` (beyond the paper; strong coupling for light structures, where the
     explicit schemes are unstable through the added mass): fixed-point sub-iterations on
     the interface state X = (S, V) at t + Δt. From X_0 = the explicit prediction, iterate
     fluid step with the wall X_k → pressure p_k at t + Δt → structure step with p_k → X̃_k,
     residual r_k = X̃_k − X_k, X_{k+1} = X_k + ω_k r_k with Aitken's relaxation
     ω_k = −ω_{k−1} r_{k−1}·(r_k − r_{k−1}) / |r_k − r_{k−1}|² (Küttler & Wall 2008),
     until |r_k| ≤ tol |X̃_k − X(t)|; past ``max_iterations`` the run stops, or with
     ``strict=False`` the step is accepted and counted in ``unconverged``.

On several MPI ranks (the fluid distributed, ``Simulation.distribute``) the structure
advances on rank ``STRUCTURE_RANK`` alone, the seed's "one more processor" (in its thread
in the parallel mode, overlapping that rank's share of the fluid): the load is agreed on
every rank (the probes and the wall reaction gather the particles of all ranks), and what
the structure gives back, the wet surface (or an error: a solve that did not converge),
is broadcast to every rank (``_from_structure``).

Diagnostics: the fluid force on the wet surface F = Σ ∫ p (−n) ds (pressure linear between
the points), the work done on the structure W = Σ ∫ p (−n)·v ds Δt, and the structure's
elastic and kinetic energy.
"""

from __future__ import annotations

import math
from concurrent.futures import ThreadPoolExecutor
from typing import TYPE_CHECKING

import numpy as np

from warpsph.fsi.probes import PressureProbes

if TYPE_CHECKING:
    from warpsph.engine.simulation import Simulation

# With several fluid steps per structural step the span is fixed at its start: its fluid
# steps start at this fraction of the CFL Δt, so that a Δt that shrinks by less than 2 %
# within the span (the wedge scenes' Δt changes by a fraction of that a step) costs no
# extra step.
SPAN_MARGIN = 0.98
STRUCTURE_RANK = 0  # the MPI rank that advances the structure in a distributed run


class CouplingError(RuntimeError):
    """The coupling cannot go on: the strong coupling's sub-iterations did not converge, or
    the fluid's load on the structure is not finite (a fluid that blew up)."""


def finite_load(pressure: np.ndarray, t: float) -> np.ndarray:
    """``pressure``, the load at the wet points at time t; CouplingError where any of it is
    not finite, rather than a structure solved under NaN."""
    bad = ~np.isfinite(pressure)
    if bad.any():
        raise CouplingError(f"the fluid's load on the structure is not finite at t = {t:.6g} s "
                            f"({int(bad.sum())} of {len(pressure)} wet points)")
    return pressure


def segment_normals(points: np.ndarray, normals: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Lengths (m,) and unit normals (m, 2) of the polyline's segments, all turned to the
    side the point normals point to (one side for the whole polyline, so that a segment
    between points whose normals cancel, the end of a beam's outline, keeps its own)."""
    seg = np.diff(points, axis=0)
    length = np.linalg.norm(seg, axis=1)
    n_seg = np.stack([-seg[:, 1], seg[:, 0]], 1) / length[:, None]
    side = np.sum(n_seg * 0.5 * (normals[1:] + normals[:-1]))
    return length, (1.0 if side >= 0.0 else -1.0) * n_seg


def nearest_segment(x: np.ndarray, a: np.ndarray, b: np.ndarray):
    """For points x (k, 2), the nearest of the segments a → b (m, 2): its index, the share
    s ∈ [0, 1] along it of the nearest point, and the distance (each (k,))."""
    ab = b - a
    s = np.einsum("ksd,sd->ks", x[:, None, :] - a[None], ab) / np.einsum("sd,sd->s", ab, ab)
    s = np.clip(s, 0.0, 1.0)
    d = np.linalg.norm(x[:, None, :] - (a[None] + s[..., None] * ab[None]), axis=2)
    seg = np.argmin(d, axis=1)
    k = np.arange(len(x))
    return seg, s[k, seg], d[k, seg]


def reaction_pressure(
    points: np.ndarray, normals: np.ndarray, x: np.ndarray, force: np.ndarray
) -> np.ndarray:
    """Pressures (m,) at the polyline's points that carry the forces ``force`` (k, 2) that
    act at ``x`` (k, 2): each force's part normal to the segment nearest to its point,
    −F·n (n the segment normals, ``segment_normals``), goes to the segment's two end points,
    shared linearly (hat functions), and p_j is their sum over ℓ_j, half the length of the
    point's segments. ``surface_force`` of the result is the forces' normal resultant on a
    straight polyline; at a corner each force keeps its own segment's normal part. The
    tangential parts (no shear at a free-slip wall) are dropped."""
    length, n_seg = segment_normals(points, normals)
    seg, share, _ = nearest_segment(x, points[:-1], points[1:])
    push = -np.sum(force * n_seg[seg], axis=1)
    nodal = np.zeros(len(points))
    np.add.at(nodal, seg, (1.0 - share) * push)
    np.add.at(nodal, seg + 1, share * push)
    half = np.zeros(len(points))
    half[:-1] += 0.5 * length
    half[1:] += 0.5 * length
    return nodal / half


def wet_tolerance(points: np.ndarray) -> float:
    """How near a wall's vertex must be to a wet point to be one."""
    return 1e-6 * max(1.0, float(np.abs(points).max()))


def track_wet_walls(sim: Simulation, points: np.ndarray) -> None:
    """Have the fluid keep its force on the walls that the wet points (k, 2) make
    (``Simulation.track_wall_reaction``), from its next step on."""
    sim.track_wall_reaction(sim.walls.kinds_at(points, sim.t, wet_tolerance(points)))


def wet_reaction_pressure(sim: Simulation, points: np.ndarray, normals: np.ndarray) -> np.ndarray:
    """Pressures (k,) at the wet points (``reaction_pressure``) from the force the water
    exerted on their walls over the fluid's last step (``track_wet_walls``): of the
    particles nearer to the wet surface than to the rigid segments of the same wall pieces
    (``WallSet.dry_segments``)."""
    x, f = sim.wall_reaction()
    dry = sim.walls.dry_segments(points, sim.t, wet_tolerance(points))
    if len(dry):
        d_wet = nearest_segment(x, points[:-1], points[1:])[2]
        d_dry = nearest_segment(x, dry[:, 0], dry[:, 1])[2]
        keep = d_wet <= d_dry
        x, f = x[keep], f[keep]
    return reaction_pressure(points, normals, x, f)


def surface_force(points: np.ndarray, normals: np.ndarray, p: np.ndarray) -> np.ndarray:
    """∫ p (−n) ds over the polyline, p linear between points, n the segment normals
    (``segment_normals``). Returns (2,)."""
    length, n_seg = segment_normals(points, normals)
    p_mid = 0.5 * (p[1:] + p[:-1])
    return -np.sum((p_mid * length)[:, None] * n_seg, axis=0)


class FSICoupling:
    """Couple a ``Simulation`` to a ``fem.Structure`` through the structure's wet surface.

    Use ``surface_at`` as the motion of the wall that the structure is part of; call
    ``step()`` instead of ``sim.step()``. The wall is the wet surface (for a thin plate in
    water on both sides, its outline: ``Structure(..., wet="both")``).
    """

    def __init__(
        self,
        sim,
        structure,
        mode: str = "parallel",
        load: str = "sampled",
        n_nearest: int = 6,
        radius: float | None = None,
        weighting: str = "nearest",
        structure_substeps: int = 1,
        fluid_steps: int = 1,
        tol: float = 1e-4,
        max_iterations: int = 30,
        omega0: float = 0.5,
        strict: bool = True,
    ):
        if mode not in ("parallel", "serial", "implicit"):
            raise ValueError(f"mode must be 'parallel', 'serial' or 'implicit', got {mode!r}")
        if load not in ("sampled", "reaction"):
            raise ValueError(f"load must be 'sampled' or 'reaction', got {load!r}")
        if structure_substeps < 1:
            raise ValueError(f"structure_substeps must be >= 1, got {structure_substeps}")
        if fluid_steps < 1:
            raise ValueError(f"fluid_steps must be >= 1, got {fluid_steps}")
        self.sim = sim
        self.structure = structure
        self.mode = mode
        self.load = load
        self.substeps = structure_substeps
        self.fluid_steps = fluid_steps
        self.tol, self.max_iterations, self.omega0 = tol, max_iterations, omega0
        self.iterations = 0
        self.strict = strict
        self.unconverged = 0  # steps accepted at max_iterations (strict=False)
        self.probes = PressureProbes(sim, n_nearest=n_nearest, radius=radius, weighting=weighting)
        self._pool = ThreadPoolExecutor(1) if mode == "parallel" else None
        pts, nrm, vel = structure.wet_surface()
        self._t0 = self._t1 = sim.t
        self._s0 = self._s1 = self.shape()
        self._extrapolate = True
        self.pressure = np.zeros(len(pts))
        self._reaction = np.zeros(len(pts))  # the reaction load of the last coupled step
        self.force = np.zeros(2)
        self.work = 0.0

    @property
    def t(self) -> float:
        return self.sim.t

    @property
    def _advances(self) -> bool:
        """Whether this process advances the structure (alone, or the structure's rank)."""
        domain = self.sim.domain
        return domain is None or domain.rank == STRUCTURE_RANK

    def _from_structure(self, fn, *args):
        """``fn(*args)`` where the structure advances, its result (or the error it raised)
        on every rank of a distributed run."""
        domain = self.sim.domain
        if domain is None:
            return fn(*args)
        result = error = None
        if self._advances:
            try:
                result = fn(*args)
            except Exception as e:  # raised on every rank, below
                error = e
        result, error = domain.comm.bcast((result, error), root=STRUCTURE_RANK)
        if error is not None:
            raise error
        return result

    def surface_at(self, t: float) -> tuple[np.ndarray, np.ndarray]:
        """Wet-surface points and velocities (n, 2) at time t within the current step."""
        (x0, v0), (x1, v1) = self._s0, self._s1
        if self._extrapolate:
            return x0 + (t - self._t0) * v0, v0
        span = self._t1 - self._t0
        a = 0.0 if span <= 0.0 else (t - self._t0) / span
        return (1.0 - a) * x0 + a * x1, (1.0 - a) * v0 + a * v1

    def shape(self) -> tuple[np.ndarray, np.ndarray]:
        """The structure's wall for the fluid now: the wet surface's points and velocities
        (n, 2)."""
        pts, _, vel = self.structure.wet_surface()
        return pts, vel

    def _advance_structure(self, dt: float) -> tuple[np.ndarray, np.ndarray]:
        for _ in range(self.substeps):
            self.structure.advance(dt / self.substeps)
        return self.shape()

    def step(self) -> float:
        """One coupled step over Δt, the fluid's CFL step (× ``fluid_steps`` × SPAN_MARGIN
        where ``fluid_steps`` > 1): one structural step (of ``structure_substeps``) and the
        fluid's steps to t + Δt (``_advance_fluid``); returns Δt."""
        sim, st = self.sim, self.structure
        dt = sim.stable_dt()
        if self.fluid_steps > 1:
            dt *= self.fluid_steps * SPAN_MARGIN
        pts, nrm, vel = self._from_structure(st.wet_surface)
        if self.load == "reaction" and sim.wall_force is None:
            track_wet_walls(sim, pts)
        self.pressure = finite_load(self._load(pts, nrm), sim.t)
        self.force = surface_force(pts, nrm, self.pressure)
        self._from_structure(st.apply_pressure, self.pressure)
        f_dot_v = self._power(pts, nrm, vel, self.pressure)
        self._t0, self._t1 = sim.t, sim.t + dt
        self._s0 = pts, vel  # the wall now: the wet surface (``shape``)
        if self.mode == "implicit":
            shape1 = self._iterate(dt)
        elif self._pool is not None:
            self._extrapolate = True
            future = self._pool.submit(self._advance_structure, dt) if self._advances else None
            self._advance_fluid(dt, nrm)
            shape1 = self._from_structure(lambda: future.result())
        else:
            shape1 = self._s1 = self._from_structure(self._advance_structure, dt)
            self._extrapolate = False
            self._advance_fluid(dt, nrm)
        self._s0 = self._s1 = shape1
        self._t0 = self._t1 = sim.t
        self._extrapolate = True
        self.work += f_dot_v * dt
        return dt

    def _load(self, pts: np.ndarray, nrm: np.ndarray) -> np.ndarray:
        """Pressures at the wet points: eq 18 now, or the reaction of the fluid's last step
        (``_advance_fluid``)."""
        return self.probes.sample(pts, nrm) if self.load == "sampled" else self._reaction

    def _advance_fluid(self, span: float, nrm: np.ndarray) -> None:
        """The fluid to t + span: one step, or with ``fluid_steps`` > 1 equal steps of what
        is left, as few as its CFL Δt allows at each (``fluid_steps`` where it holds). With
        the reaction load, the force the water exerted on the wet surface over the last of
        them, as pressures at its points (``_reaction``, the next coupled step's load: like
        eq 18's sample, the latest the fluid has; a mean over the span would lag by half a
        span more)."""
        sim = self.sim
        t1 = sim.t + span
        while True:
            dt = span
            if self.fluid_steps > 1:
                left = t1 - sim.t
                n = left / sim.stable_dt()
                # a blown-up state (NaN) takes what is left in one step: the run's checks
                # then stop it, with their message and checkpoint
                dt = left / max(1, math.ceil(n - 1e-9)) if math.isfinite(n) else left
            sim.step(dt)
            if self.fluid_steps == 1 or sim.t >= t1 - 1e-9 * span:
                break
        if self.load == "reaction":
            self._reaction = wet_reaction_pressure(sim, self.surface_at(sim.t)[0], nrm)

    def _iterate(self, dt: float) -> tuple[np.ndarray, np.ndarray]:
        """Strongly coupled step (see the module docstring); returns the wall shape."""
        sim, st = self.sim, self.structure
        fluid0, struct0 = sim.get_state(), st.get_state()
        shape = self._s0[0].shape
        x_n = np.concatenate([a.ravel() for a in self._s0])
        x = np.concatenate([a.ravel() for a in self._from_structure(self._advance_structure, dt)])
        r_prev, omega = None, self.omega0
        for k in range(1, self.max_iterations + 1):
            self._s1 = (x[: x.size // 2].reshape(shape), x[x.size // 2 :].reshape(shape))
            self._extrapolate = False
            if k > 1:
                sim.set_state(fluid0)
            nrm = self._from_structure(st.wet_surface)[1]
            self._advance_fluid(dt, nrm)
            p = finite_load(self._load(self._s1[0], nrm), sim.t)
            st.set_state(struct0)
            self._from_structure(st.apply_pressure, p)
            shape1 = self._from_structure(self._advance_structure, dt)
            x_new = np.concatenate([a.ravel() for a in shape1])
            r = x_new - x
            self.iterations = k
            if np.linalg.norm(r) <= self.tol * np.linalg.norm(x_new - x_n):
                return shape1
            if r_prev is not None:
                dr = r - r_prev
                omega = -omega * float(r_prev @ dr) / float(dr @ dr)
            x, r_prev = x + omega * r, r
        if not self.strict:
            self.unconverged += 1
            return shape1
        raise CouplingError(
            f"strong coupling did not converge in {self.max_iterations} iterations at "
            f"t = {sim.t:.6g} s: |r| = {np.linalg.norm(r):.3g}, tol {self.tol:g}"
        )

    @staticmethod
    def _power(pts, nrm, vel, p) -> float:
        """∫ p (−n)·v ds, n the segment normals (``segment_normals``), p and v at the
        segments' midpoints."""
        length, n_seg = segment_normals(pts, nrm)
        v_mid = 0.5 * (vel[1:] + vel[:-1])
        p_mid = 0.5 * (p[1:] + p[:-1])
        return float(-np.sum(p_mid * np.sum(n_seg * v_mid, axis=1) * length))

    def get_state(self) -> dict:
        """Fluid, structure (with its Newmark history) and coupling buffers."""
        st = {f"fluid_{k}": v for k, v in self.sim.get_state().items()}
        st.update({f"structure_{k}": v for k, v in self.structure.get_state().items()})
        st.update(coupling_work=self.work, coupling_force=self.force.copy(),
                  coupling_pressure=self.pressure.copy(), coupling_unconverged=self.unconverged)
        if self.sim.wall_force is not None:
            st["coupling_reaction"] = self._reaction.copy()
        return st

    def set_state(self, state: dict) -> None:
        self.structure.set_state({k[10:]: v for k, v in state.items()
                                  if k.startswith("structure_")})
        self._t0 = self._t1 = float(state["fluid_t"])
        self._s0 = self._s1 = self.shape()
        self._extrapolate = True
        self.work = float(state["coupling_work"])
        self.force = np.asarray(state["coupling_force"], float)
        self.pressure = np.asarray(state["coupling_pressure"], float)
        self.unconverged = int(state["coupling_unconverged"])
        self.sim.set_state({k[6:]: v for k, v in state.items() if k.startswith("fluid_")})
        if "coupling_reaction" in state:
            track_wet_walls(self.sim, self._s0[0])
            self._reaction = np.asarray(state["coupling_reaction"], float)

    def energy(self) -> tuple[float, float]:
        return self.structure.energy()

    def frame(self):
        """Structure mesh for output: reference points (n, 3) (current = points +
        displacement, as ParaView's Warp By Vector draws it), cells and fields."""
        st = self.structure
        pts = st.model.nodes
        conn, vtk_type = st.mesh_cells()
        p3 = np.zeros((len(pts), 3))
        p3[:, :2] = pts
        return p3, [(vtk_type, conn)], st.point_fields()

    def close(self) -> None:
        """Shut down the structure's thread and the fluid's kernel threads."""
        if self._pool is not None:
            self._pool.shutdown()
            self._pool = None
        self.sim.close()
