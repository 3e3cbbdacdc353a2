"""Coupling: the FEM load vector equals the integral of the sampled pressure over
the wet surface (one face, or both faces and the end); a structure held rigid reproduces
the rigid-wall result; a wet point samples only the water on its own side. The reaction
load: the walls' force is the fluid's momentum rate, and the structure receives it."""

import numpy as np
import pytest
from helpers import build_scene, run_to_end

from fem import Beam, Material, Structure
from scenes import elastic_wedge
from warpsph.boundary.walls import Wall
from warpsph.engine.particles import Particles, lattice
from warpsph.engine.simulation import Simulation, SPHConfig
from warpsph.fsi.coupling import SPAN_MARGIN, reaction_pressure, surface_force
from warpsph.fsi.probes import PressureProbes
from warpsph.sph.eos import TaitEOS


def test_load_vector_equals_pressure_integral():
    mat = Material(E=67.5e9, nu=0.34, rho=2700.0)
    beam = Beam.polyline(
        [(0.0, 0.0), (0.6, 0.6 * np.tan(np.radians(10.0)))],
        n_elements=30,
        thickness=0.04,
        material=mat,
        plate_strip=True,
    )
    st = Structure(beam, supports={0: "clamped", -1: "clamped"}, wet=-1)
    pts, nrm, _ = st.wet_surface()
    p = 1e6 * (1.0 + 3.0 * pts[:, 0])  # linear in x: linear between the points too
    st.apply_pressure(p)
    load = st.pressure_load()
    dofs = beam.node_dofs[:, :2]
    total = np.array([load[dofs[:, 0]].sum(), load[dofs[:, 1]].sum()])
    expected = surface_force(pts, nrm, p)
    assert np.allclose(total, expected, rtol=1e-10)
    # a uniform pressure p on the wet length L gives p L
    st.apply_pressure(np.full(len(pts), 2e5))
    load = st.pressure_load()
    length = np.sum(np.linalg.norm(np.diff(pts, axis=0), axis=1))
    force = np.hypot(load[dofs[:, 0]].sum(), load[dofs[:, 1]].sum())
    assert abs(force - 2e5 * length) < 1e-9 * force


def test_rigid_structure_reproduces_rigid_wall():
    """Panel clamped at every node (rigid) against the same wedge as a prescribed rigid
    wall (the panel's wet face translating at 30 m/s): the vertical force agrees."""
    small = {"t_end": 0.0012, "tank_width": 0.9, "tank_depth": 0.45,  # cheap; echoes alike
             "c0": 2000.0}
    coupled = build_scene(elastic_wedge, rigid=True, **small)
    s_coupled = run_to_end(coupled)
    assert np.abs(s_coupled["w_B"]).max() < 1e-9
    # same scene, the wall motion replaced by the rigid translation of the initial face
    rigid = build_scene(elastic_wedge, rigid=True, **small)
    pts0, vel0 = rigid.stepper.surface_at(0.0)
    wall = rigid.sim.walls.walls[0]
    motion = wall.motion
    speed = np.array([0.0, -rigid.params["speed"]])

    def translated(t, motion=motion):
        p, v = motion(t)
        n = len(pts0)
        p[1 : n + 1] = pts0[::-1] + t * speed
        p[0] = p[1] + (0.0, 0.3)
        v[: n + 1] = speed
        return p, v

    wall.motion = translated
    s_rigid = run_to_end(rigid)
    f_c = np.interp(0.001, s_coupled["t"], s_coupled["F_y"])
    f_r = np.interp(0.001, s_rigid["t"], s_rigid["F_y"])
    assert f_c > 0 and abs(f_c - f_r) < 0.01 * f_r
    coupled.stepper.close()
    rigid.stepper.close()


def test_outline_load_equals_pressure_integral():
    """Both faces and the free end (wet="both"): the load's resultant is the pressure
    integral over the whole outline, the end face included (pressure linear in x, y)."""
    beam = Beam.polyline([(0.1, 0.08), (0.1, 0.0)], 12, 0.005, Material(12e6, 0.4, 1100.0))
    st = Structure(beam, supports={0: "clamped"}, wet="both")
    pts, nrm, _ = st.wet_surface()
    p = 1e3 * (2.0 - 5.0 * pts[:, 1] + 30.0 * (pts[:, 0] - 0.1))
    st.apply_pressure(p)
    load = st.pressure_load()
    dofs = beam.node_dofs[:, :2]
    total = np.array([load[dofs[:, 0]].sum(), load[dofs[:, 1]].sum()])
    assert np.allclose(total, surface_force(pts, nrm, p), rtol=1e-10)
    assert abs(total[1]) > 1.0  # the end face's share: the test sees it


def still_water(x: np.ndarray, walls: list[Wall]) -> tuple[Simulation, PressureProbes]:
    """Water at rest at the points x (dx = 2 mm, slightly compressed: p > 0) within
    ``walls``, and eq-18 probes on it."""
    dx = 0.002
    parts = Particles.from_numpy(x, np.full(len(x), dx * dx), np.full(len(x), 1001.0),
                                 np.zeros_like(x), "cpu")
    sim = Simulation(parts, walls, SPHConfig(dx=dx, eos=TaitEOS(c0=20.0), gravity=(0, 0, 0)))
    return sim, PressureProbes(sim, n_nearest=6)


def test_probes_read_the_water_on_their_own_side():
    """A face whose water is on the other side of a thin plate reads 0 with its normal
    (it is dry), the water's pressure without it."""
    underside = Wall(np.array([[0.06, 0.0], [-0.02, 0.0]]))  # the water below it
    sim, probes = still_water(lattice([0.0, -0.02], [0.04, 0.0], 0.002), [underside])
    dry_face = np.array([[0.02, 0.003]])  # the top of a 3 mm plate lying on the water
    p_water = float(sim.p.p.numpy()[0])
    assert p_water > 0.0
    assert probes.sample(dry_face)[0] == pytest.approx(p_water, rel=1e-5)
    assert probes.sample(dry_face, np.array([[0.0, 1.0]]))[0] == 0.0
    wet_face = np.array([[0.02, 0.0]])
    assert probes.sample(wet_face, np.array([[0.0, -1.0]]))[0] == pytest.approx(p_water, rel=1e-5)


def test_a_wall_point_is_dry_beyond_the_water_s_edge():
    """Water on a floor (y = 0) for x in [0, 0.04], its edge a free surface at x = 0 (the
    particles' cells end there): floor points read the water's pressure where the water,
    with its mirror, fills half the kernel's support or more (x > 0), and 0 beyond the edge
    (x < 0), though the edge's particles lie within the sampling radius 2h of them."""
    floor = Wall(np.array([[-0.02, 0.0], [0.06, 0.0]]))
    sim, probes = still_water(lattice([0.0, 0.0], [0.04, 0.02], 0.002), [floor])
    p_water = float(sim.p.p.numpy()[0])
    h = sim.h
    points = np.array([[-1.5 * h, 0.0], [-0.5 * h, 0.0], [0.5 * h, 0.0], [0.02, 0.0]])
    up = np.tile([0.0, 1.0], (len(points), 1))
    assert np.all(probes.sample(points) > 0.0)  # all of them within 2h of the water
    assert probes.sample(points, up) == pytest.approx([0.0, 0.0, p_water, p_water], rel=1e-5)


def test_a_wet_corner_is_wet():
    """Water at rest filling the corner of a tank (floor y = 0, side x = 0, its cells ending
    at both): the corner and the floor next to it read the water's pressure. At the corner
    the water alone fills a quarter of the kernel's support, with the floor's mirror 0.498 of
    it (the lattice's sum, below the wet level 1/2); with the mirrors across both walls and
    the corner's double mirror the whole support."""
    tank = Wall(np.array([[0.0, 0.04], [0.0, 0.0], [0.06, 0.0]]))
    sim, probes = still_water(lattice([0.0, 0.0], [0.04, 0.02], 0.002), [tank])
    p_water = float(sim.p.p.numpy()[0])
    points = np.array([[0.0, 0.0], [0.25 * sim.h, 0.0], [sim.h, 0.0]])
    up = np.tile([0.0, 1.0], (len(points), 1))
    assert probes.sample(points, up) == pytest.approx([p_water] * 3, rel=1e-5)


def test_reaction_pressure_carries_the_forces():
    """Forces at points near a straight polyline become pressures at its points whose
    integral (``surface_force``) is the forces' normal resultant; one force is shared
    between its segment's two ends linearly; at a corner (a plate's end face) a force keeps
    its own segment's normal part."""
    pts = np.stack([np.linspace(0.0, 0.6, 13), np.linspace(0.0, 0.1, 13)], 1)
    n = np.array([0.1, -0.6]) / np.hypot(0.1, 0.6)  # into the water, below the line
    tangent = np.array([-n[1], n[0]])
    nrm = np.tile(n, (len(pts), 1))
    rng = np.random.default_rng(4)
    s = rng.uniform(0.0, 1.0, 40)
    x = pts[0] + s[:, None] * (pts[-1] - pts[0]) + rng.uniform(0.001, 0.01, (40, 1)) * n
    f = -rng.uniform(1e3, 5e3, (40, 1)) * n + rng.uniform(-1e2, 1e2, (40, 1)) * tangent
    p = reaction_pressure(pts, nrm, x, f)
    assert np.all(p >= 0.0)
    assert np.allclose(surface_force(pts, nrm, p), (f @ n).sum() * n, rtol=1e-12)
    # one force 30 % of the way along segment 4: 0.7 of it to point 4, 0.3 to point 5
    one = reaction_pressure(pts, nrm, (0.7 * pts[4] + 0.3 * pts[5])[None], -1e3 * n[None])
    assert np.flatnonzero(one).tolist() == [4, 5]
    assert one[4] / one[5] == pytest.approx(0.7 / 0.3, rel=1e-12)
    # a vertical plate's face and its 5 mm end, the water on the right: a horizontal push
    # on the face next to the end goes to the face's last point, whose pressure acts on
    # the face and the end in proportion to their lengths (a continuous pressure's load)
    plate = np.array([[0.0, 0.1], [0.0, 0.05], [0.0, 0.0], [-0.005, 0.0]])
    normals = np.array([[1.0, 0.0], [1.0, 0.0], [0.7, -0.7], [0.0, -1.0]])
    p = reaction_pressure(plate, normals, np.array([[0.002, 0.001]]), np.array([[-1.0, 0.0]]))
    share = 0.98 * np.array([0.05, 0.005]) / 0.055  # 0.02 to the face's middle point
    assert np.allclose(surface_force(plate, normals, p), [-0.02 - share[0], share[1]])


def test_wall_reaction_is_the_fluids_momentum_rate():
    """The force the particles exert on all the walls, averaged over a step with the RK4
    weights, is minus the fluid's momentum change over the step less gravity's: Newton's
    third law, to float32 round-off. Water in a closed box, sloshing."""
    dx = 0.01
    x = lattice([0.0, 0.0], [0.3, 0.2], dx)
    v = np.stack([0.5 * np.sin(np.pi * x[:, 1] / 0.2), np.zeros(len(x))], 1)
    parts = Particles.from_numpy(x, np.full(len(x), dx * dx), np.full(len(x), 1000.0), v, "cpu")
    box = Wall([(0.0, 0.3), (0.0, 0.0), (0.3, 0.0), (0.3, 0.3)], name="box")
    sim = Simulation(parts, [box], SPHConfig(dx=dx, eos=TaitEOS(c0=20.0), gravity=(0, -9.81, 0)))
    kinds = np.ones(sim.walls.n_pieces + sim.walls.n_corners, np.int32)
    sim.track_wall_reaction(kinds)
    mass = float(sim.p.m.numpy().sum())
    for _ in range(3):
        p0 = sim.momentum()
        dt = sim.step()
        rate = (sim.momentum() - p0) / dt
        force = sim.wall_force.numpy().astype(np.float64).sum(axis=0)
        expected = np.array([0.0, -9.81 * mass, 0.0]) - rate
        assert np.abs(force - expected).max() < 1e-4 * 9.81 * mass, (force, expected)
    assert abs(force[0]) > 0.05 * 9.81 * mass  # the slosh pushes on the side walls


def test_reaction_load_is_what_the_fluid_felt():
    """The elastic wedge, held rigid, loaded with the wall reaction: the load's vertical
    resultant at each step is the fluid's momentum change over the step before (no other
    wall touches the water's vertical momentum before the tank's echo), within 2 % (the
    face's tangential share is dropped; the eq-18 load is about 1.5 times as much); the
    walls tracked are the face (with the frame) and the keel's corner, not the symmetry
    plane or the tank."""
    case = build_scene(elastic_wedge, rigid=True, load="reaction", t_end=0.0003)
    coupling, sim = case.stepper, case.sim
    rates = []
    for _ in range(40):
        p0 = sim.momentum()[1]
        dt = coupling.step()  # under the load of the step before's reaction
        rates.append((coupling.force[1], -(sim.momentum()[1] - p0) / dt))
    walls = sim.walls
    marked = np.flatnonzero(sim._reaction_kinds.numpy()) - walls.n_corners
    assert marked.tolist() == [-1, 0]  # the keel corner (kind −1), the frame + face piece
    pts = coupling.surface_at(sim.t)[0]
    frame = walls.dry_segments(pts, sim.t, 1e-6)  # the frame above the chine, not loaded
    assert frame.shape == (1, 2, 2) and np.allclose(frame[0, 1], pts[-1])
    applied, felt = np.array(rates).T
    assert felt[-1] > 1e5
    assert np.allclose(applied[1:], felt[:-1], rtol=0.02)  # less the tangential share
    coupling.close()


def test_a_structural_step_may_span_several_fluid_steps():
    """The seed paper's option: one structural step over m fluid steps. The elastic wedge
    (10 mm, small tank, c0 = 2000 m/s, to 1 ms, the reaction load) with m = 2 and 4 takes
    a half and a quarter of the structural steps (the fluid a few more steps, where its CFL
    step shrinks within a span). Holding the load over a span lags the panel: w_B at 0.95 ms
    comes out below the step-by-step run's, first order in the span: the m = 4 lag is
    (4·0.98 − 1)/(2·0.98 − 1) = 3.0 times the m = 2 one, checked between 2 and 4."""
    runs = {}
    for m in (1, 2, 4):
        case = build_scene(elastic_wedge, fluid_steps=m, t_end=0.001, tank_width=0.9,
                           tank_depth=0.45, load="reaction", c0=2000.0)
        series = run_to_end(case)
        w = float(np.interp(0.00095, series["t"], series["w_B"]))  # all runs reach 1 ms
        runs[m] = (w, case.stepper.structure.step, case.sim.step_count)
        case.stepper.close()
    (w1, s1, f1), (w2, s2, f2), (w4, s4, f4) = runs[1], runs[2], runs[4]
    assert s1 == f1 and w1 > 1e-3
    for m, s, f in ((2, s2, f2), (4, s4, f4)):
        assert abs(s - f1 / (m * SPAN_MARGIN)) <= 1 and f1 <= f < 1.05 * f1, (m, s, f, f1)
    assert w4 < w2 < w1
    assert 2.0 < (w1 - w4) / (w1 - w2) < 4.0, (w1, w2, w4)
