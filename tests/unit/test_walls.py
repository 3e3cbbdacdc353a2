"""How water meets a wall.

The force of a floor on water at a uniform pressure p is p·L through the wall-pair fluxes
(the continuum's value) when the first row sits dx/2 above it, on square and on stretched
lattices, and grows as the row comes closer: the wall pushes back harder.

A floor driven up into water at rest at speed V (a piston) sets the water behind the front
moving at V, at the pressure of the weak shock of the Tait EOS, p = ρ0 (c0 + (γ + 1) V/4) V
(the shock speed of a weak shock, c0 plus (γ + 1)/4 of the jump in velocity: Whitham 1974,
Linear and Nonlinear Waves, §6.1, for p ∝ ρ^γ), to 1 %.

Walls hold no tension (fluxes.py, SPHConfig.wall_p_min): water under tension (ρ < ρ0,
p ≈ −490 Pa) filling a closed box leaves the walls, which cannot pull it; with the clip off,
the mirror images hold it in equilibrium, at rest to round-off."""

import numpy as np
import pytest

from warpsph.boundary.walls import Wall, corner_boxes
from warpsph.engine.particles import Particles, lattice
from warpsph.engine.simulation import Simulation, SPHConfig
from warpsph.sph.eos import TaitEOS


def floor_row_speed(wall_p_min: float) -> tuple[float, float]:
    """(mean v_y of the row on the floor after 2 steps, the mean pressure at the start)."""
    dx = 0.01
    x = lattice([0.0, 0.0], [0.1, 0.1], dx)
    eos = TaitEOS(c0=10.0)
    rho = np.full(len(x), 0.995 * eos.rho0)
    parts = Particles.from_numpy(x, np.full(len(x), dx * dx), rho, np.zeros_like(x), "cpu")
    box = Wall([(0.0, 0.0), (0.1, 0.0), (0.1, 0.1), (0.0, 0.1)], closed=True, name="box")
    cfg = SPHConfig(dx=dx, eos=eos, gravity=(0.0, 0.0, 0.0), wall_p_min=wall_p_min)
    sim = Simulation(parts, [box], cfg)
    p0 = float(sim.p.p.numpy().mean())
    for _ in range(2):
        sim.step()
    f = sim.fields()
    row = (x[:, 1] < dx) & (np.abs(x[:, 0] - 0.05) < 0.03)  # away from the corners
    return float(f["velocity"][row, 1].mean()), p0


def test_water_under_tension_leaves_walls_that_cannot_pull():
    v_clip, p0 = floor_row_speed(0.0)
    v_held, _ = floor_row_speed(-np.inf)
    assert p0 < -400.0
    # |p| / (ρ dx) · t ≈ 0.18 m/s: the order of the speed away from the floor
    assert v_clip > 0.05
    assert abs(v_held) < 1e-6


def test_wall_p_min_rejects_nan():
    with pytest.raises(ValueError, match="wall_p_min"):
        SPHConfig(dx=0.01, wall_p_min=float("nan"))


def floor_force(spacing: tuple[float, float], gap: float) -> float:
    """Total force of an open floor on a uniform-pressure layer of water (no gravity), over
    p·L; the rows ``spacing`` (× dx) apart, the first at ``gap`` × dx above the floor."""
    dx, length = 0.01, 0.6
    a, b = spacing
    xs, ys = np.meshgrid(np.arange(a * dx / 2, length, a * dx), np.arange(gap * dx, 0.2, b * dx))
    x = np.stack([xs.ravel(), ys.ravel()], 1)
    eos = TaitEOS(c0=1000.0)
    rho = np.full(len(x), 1.001 * eos.rho0)
    parts = Particles.from_numpy(x, np.full(len(x), a * b * dx * dx), rho, np.zeros_like(x), "cpu")
    floor = Wall([(-1.0, 0.0), (length + 1.0, 0.0)], name="floor")
    sim = Simulation(parts, [floor], SPHConfig(dx=dx, eos=eos, gravity=(0.0, 0.0, 0.0)))
    sim.rates(0.0)
    # fluid pairs cancel: the total rate of momentum is the floor's force
    force = float(sim.integrator.rate.mom.numpy()[:, 1].astype(np.float64).sum())
    return force / (float(sim.p.p.numpy().mean()) * length)


@pytest.mark.parametrize("spacing", [(1.0, 1.0), (1.33, 0.75)])
def test_floor_force_on_uniform_pressure_is_p_times_length(spacing):
    assert floor_force(spacing, 0.5 * spacing[1]) == pytest.approx(1.0, abs=0.005)


def test_floor_pushes_harder_on_a_row_that_comes_closer():
    assert floor_force((1.0, 1.0), 0.4) > 1.1


def ghosts_of(point, walls) -> np.ndarray:
    """Ghost positions of one particle at ``point`` near ``walls``."""
    dx = 0.01
    x = np.array([point], float)
    rho = np.full(1, 1000.0)
    parts = Particles.from_numpy(x, np.full(1, dx * dx), rho, np.zeros_like(x), "cpu")
    sim = Simulation(parts, walls, SPHConfig(dx=dx, eos=TaitEOS(c0=10.0), gravity=(0.0, 0.0, 0.0)))
    sim.make_ghosts(0.0)
    return sim.ghosts.arrays.points.numpy()[1 : 1 + sim.n_ghosts, :2]


def test_convex_vertex_of_an_open_wall_mirrors_radially():
    # a right turn at the origin: water above the first segment and right of the second,
    # the particle nearest to the vertex; its ghost is its point reflection through it
    wall = Wall([(-0.1, 0.0), (0.0, 0.0), (0.0, -0.1)], name="step")
    g = ghosts_of((0.003, 0.004), [wall])
    assert g.shape == (1, 2)
    assert g[0] == pytest.approx((-0.003, -0.004), abs=1e-7)


def test_driven_floor_sets_water_moving_at_the_weak_shock_pressure():
    speed, c0, dx = 2.0, 100.0, 0.005
    width, height = 0.2, 0.3
    x = lattice([0.0, 0.0], [width, height], dx)
    eos = TaitEOS(c0=c0)
    parts = Particles.from_numpy(x, np.full(len(x), dx * dx), np.full(len(x), 1000.0),
                                 np.zeros_like(x), "cpu")

    def box(t: float):
        y = speed * t  # the floor moves up; the side walls stand
        p = np.array([(0.0, 2.0 * height), (0.0, y), (width, y), (width, 2.0 * height)])
        return p, np.array([(0.0, 0.0), (0.0, speed), (0.0, speed), (0.0, 0.0)])

    sim = Simulation(parts, [Wall(box(0.0)[0], motion=box)],
                     SPHConfig(dx=dx, eos=eos, gravity=(0.0, 0.0, 0.0)))
    while sim.t < 0.4 * height / c0:
        sim.step()
    f = sim.fields()
    floor, front = speed * sim.t, (c0 + 2.0 * speed) * sim.t
    behind = (f["x"][:, 1] > floor + 0.2 * front) & (f["x"][:, 1] < floor + 0.7 * front)
    behind &= np.abs(f["x"][:, 0] - 0.5 * width) < 0.25 * width
    assert behind.sum() > 100
    gamma = eos.gamma
    shock = 1000.0 * (c0 + 0.25 * (gamma + 1.0) * speed) * speed
    assert abs(f["velocity"][behind, 1].mean() / speed - 1.0) < 0.01
    assert abs(f["pressure"][behind].mean() / shock - 1.0) < 0.01
    # the acoustic value ρ0 c0 V alone is 4 % lower: the test sees the shock's correction
    assert f["pressure"][behind].mean() / (1000.0 * c0 * speed) > 1.03


@pytest.mark.parametrize("turn_deg", [35.0, 90.0, 140.0, 175.0])
def test_corner_box_holds_every_point_within_reach_of_both_lines(turn_deg):
    # the box that spares most particles the corner's mirrors must not drop one that has
    # them: sample the parallelogram |d1|, |d2| < r of corners turning by 35°-175°
    rng = np.random.default_rng(3)
    r = 0.02
    for rot in rng.uniform(0.0, 2.0 * np.pi, 4):
        a_in, a_out = rot, rot + np.radians(turn_deg)
        t1 = np.array([np.cos(a_in), np.sin(a_in), 0.0])
        t2 = np.array([np.cos(a_out), np.sin(a_out), 0.0])
        c = np.array([0.3, -0.2, 0.0])
        x = np.array([c - 0.5 * t1, c, c + 0.5 * t2])
        lo, hi = corner_boxes(x, np.array([[0, 1, 2]]), r)
        n1, n2 = np.array([-t1[1], t1[0], 0.0]), np.array([-t2[1], t2[0], 0.0])
        d = rng.uniform(-r, r, (4000, 2))
        d[:8] = r * np.array([[1, 1], [1, -1], [-1, 1], [-1, -1]] * 2)  # the far vertices
        # x − c = α t1 + β t2 with d1 = β t2·n1 and d2 = α t1·n2
        pts = c + np.outer(d[:, 1] / (t1 @ n2), t1) + np.outer(d[:, 0] / (t2 @ n1), t2)
        assert np.allclose((pts - c) @ n1, d[:, 0]) and np.allclose((pts - c) @ n2, d[:, 1])
        assert np.all(pts[:, :2] >= lo[0, :2]) and np.all(pts[:, :2] <= hi[0, :2])
        # and it is the parallelogram's box, not much more
        assert np.allclose(hi[0, :2] - lo[0, :2], np.ptp(pts[:8, :2], axis=0), rtol=2e-3)


@pytest.mark.parametrize("interior_deg", [90.0, 100.0, 120.0, 135.0, 145.0])
def test_a_corner_s_images_fill_the_rest_of_the_kernel_support_once(interior_deg):
    # water filling a V of interior angle Θ within 2h of its corner, uniformly: its ghosts,
    # images at the same distance from the corner, fill the rest of the disc at the water's
    # density, in every 10° sector (ghosts.image_reach); the mirrors of the particles within
    # 90° of a line and the double mirror behind both lines alone do so only at 90° (at
    # 120° they leave a 30° sector empty and fill another twice)
    theta = np.radians(interior_deg)
    half = 0.5 * theta
    left = (-np.sin(half), np.cos(half))
    right = (np.sin(half), np.cos(half))
    wall = Wall([(0.5 * left[0], 0.5 * left[1]), (0.0, 0.0), (0.5 * right[0], 0.5 * right[1])],
                name="vee")
    dx = 0.01
    radius = 2.0 * 1.5 * dx
    rng = np.random.default_rng(5)
    n = 20000
    r = radius * np.sqrt(rng.uniform(0.0, 1.0, n))
    phi = np.pi / 2 + half - rng.uniform(0.0, theta, n)  # from the left arm to the right
    pts = np.column_stack([r * np.cos(phi), r * np.sin(phi), np.zeros(n)])
    parts = Particles.from_numpy(pts, np.full(n, dx * dx), np.full(n, 1000.0),
                                 np.zeros((n, 3)), "cpu")
    sim = Simulation(parts, [wall], SPHConfig(dx=dx, eos=TaitEOS(c0=10.0),
                                               gravity=(0.0, 0.0, 0.0)))
    sim.make_ghosts(0.0)
    g = sim.ghosts.arrays.points.numpy()[n:][: sim.n_ghosts, :2]
    g = g[np.hypot(g[:, 0], g[:, 1]) < radius]  # the parked ones lie far away
    # each image's angle clockwise from the right arm round to the left one, in (0, 2π − Θ)
    beyond = (np.pi / 2 - half - np.arctan2(g[:, 1], g[:, 0])) % (2.0 * np.pi)
    rest = 2.0 * np.pi - theta
    assert beyond.max() < rest + 1e-4
    edges = np.linspace(0.0, rest, int(round(np.degrees(rest) / 10.0)) + 1)
    counts = np.histogram(beyond, bins=edges)[0]
    density = counts / (n * np.diff(edges) / theta)
    assert np.allclose(density, 1.0, atol=0.1), density.round(2)
