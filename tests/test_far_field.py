"""Absorbing (far-field) boundaries (walls.py, fluxes.far_field_pair).

A plane acoustic pulse travels down a channel of free-slip walls onto its floor. Linear
acoustics: a rigid floor reflects it whole (reflection coefficient +1); the characteristic
far-field condition p = ρ0 c0 u_n reflects none of it at normal incidence (Engquist & Majda
1977, Math. Comp. 31: the first-order absorbing condition, reflection (cos θ − 1)/(cos θ + 1)
at incidence θ). Measured at dx = 5 mm, a Gaussian pulse of σ = 5 dx: +0.91 rigid (the
pulse loses 9 % of its peak on its way), −0.023 absorbing (−0.046 at dx = 10 mm, −0.018 at
2.5 mm with σ = 10 dx)."""

import numpy as np
import pytest

from warpsph.eos import TaitEOS
from warpsph.particles import Particles, lattice
from warpsph.simulation import Simulation, SPHConfig
from warpsph.walls import Wall, WallSet

C0 = 100.0
DEPTH, WIDTH = 1.0, 0.1
START, PROBE = -0.3, -0.6  # the pulse's centre at t = 0 and the probed row, m


def channel(floor: str, dx: float = 0.005, sigma: float = 0.025, amplitude: float = 1.0e4):
    """The channel [0, 0.1] × [−1, 0] under a rigid lid, its floor ``floor``, and water
    carrying a pulse p = P exp(−(y − y0)²/2σ²) moving down (v = −p/(ρ0 c0))."""
    eos = TaitEOS(c0=C0)
    x = lattice([0.0, -DEPTH], [WIDTH, 0.0], dx)
    p = amplitude * np.exp(-0.5 * ((x[:, 1] - START) / sigma) ** 2)
    v = np.zeros_like(x)
    v[:, 1] = -p / (eos.rho0 * C0)
    parts = Particles.from_numpy(x, np.full(len(x), dx * dx), eos.density(p), v, "cpu")
    outline = [(0.0, 0.0), (0.0, -DEPTH), (WIDTH, -DEPTH), (WIDTH, 0.0), (0.0, 0.0)]
    wall = Wall(outline, absorbing=(1,) if floor == "absorbing" else (), name="channel")
    cfg = SPHConfig(dx=dx, eos=eos, gravity=(0.0, 0.0, 0.0))
    return Simulation(parts, [wall], cfg), dx


def reflection(floor: str) -> float:
    """The largest |p| at the probed row after the pulse's return from the floor, over its
    peak on the way down."""
    sim, dx = channel(floor)
    t, times, pressure = 0.0, [], []
    while t < 1.3 * DEPTH / C0:
        t += sim.step()
        row = np.abs(sim.p.x.numpy()[:, 1] - PROBE) < 0.5 * dx
        times.append(t)
        pressure.append(sim.p.p.numpy()[row].mean())
    times, pressure = np.array(times), np.array(pressure)
    incident = pressure[times < 0.6 * DEPTH / C0].max()  # passes the probe at 3 ms
    back = pressure[times > 0.8 * DEPTH / C0]  # returns at 11 ms
    return float(back[np.abs(back).argmax()] / incident)


def test_a_rigid_floor_reflects_the_pulse():
    assert reflection("rigid") > 0.8  # measured 0.91


def test_an_absorbing_floor_lets_the_pulse_out():
    assert abs(reflection("absorbing")) < 0.04  # measured −0.023


def test_absorbing_segments_must_make_whole_pieces():
    straight = [(0.0, 0.0), (0.0, -1.0), (0.5, -1.0), (1.0, -1.0), (1.0, 0.0)]
    eos = TaitEOS(c0=C0)
    cfg = SPHConfig(dx=0.1, eos=eos, gravity=(0.0, 0.0, 0.0))
    parts = Particles.from_numpy(np.array([[0.5, -0.5]]), np.array([0.01]),
                                 np.array([eos.rho0]), np.zeros((1, 2)), "cpu")
    with pytest.raises(ValueError, match="share a piece"):  # half the floor absorbing
        Simulation(parts, [Wall(straight, absorbing=(1,))], cfg)
    with pytest.raises(ValueError, match="absorbing segment 4 out of its 4"):
        Wall(straight, absorbing=(4,))
    gravity = SPHConfig(dx=0.1, eos=eos, gravity=(0.0, -9.81, 0.0))
    with pytest.raises(ValueError, match="gravity"):
        Simulation(parts, [Wall(straight, absorbing=(1, 2))], gravity)
    with pytest.raises(ValueError, match=r"'lift': its absorbing .* moves at \[0.0, 0.5\]"):
        Simulation(parts, [Wall(straight, velocity=(0.0, 0.5), absorbing=(1, 2), name="lift")],
                   cfg)


def test_absorbing_ghosts_copy_the_velocity_others_mirror_it():
    """Water moving at (0.3, −0.2) m/s over an absorbing floor, between reflecting sides:
    the floor's ghosts (and those of its corners) carry the source's velocity, the sides'
    the mirror image (V_G,n = −V_i,n)."""
    sim, _ = channel("absorbing", dx=0.02)
    sim.p.v.assign(np.tile(np.float32([0.3, -0.2, 0.0]), (sim.n, 1)))
    sim.make_ghosts(0.0)
    n = sim.n_ghosts
    kinds = sim.gkind.numpy()[:n] + sim.walls.n_corners
    absorbing = sim.walls.kind_absorbing.numpy()[kinds] == 1
    gv = sim.gv.numpy()[:n, :2]
    assert absorbing.any() and (~absorbing).any()
    assert np.allclose(gv[absorbing], [0.3, -0.2])
    side = ~absorbing & (sim.gkind.numpy()[:n] >= 0)  # single mirrors: the sides and the lid
    mirrored = np.isclose(gv[side], [-0.3, -0.2]).all(1) | np.isclose(gv[side], [0.3, 0.2]).all(1)
    assert mirrored.all()


def test_the_corners_of_an_absorbing_piece_absorb():
    """A closed box, its side x = 1 absorbing: that piece and its two corners are absorbing
    kinds, the other three pieces and the corners at x = 0 are not."""
    box = Wall([(0.0, 0.0), (1.0, 0.0), (1.0, 1.0), (0.0, 1.0)], closed=True, absorbing=(1,))
    walls = WallSet([box], reach=0.1, device="cpu")
    assert (walls.n_pieces, walls.n_corners) == (4, 4)
    kinds = walls.kind_absorbing.numpy()  # index kind + n_corners: corner q at 3 − q
    corners, pieces = kinds[:4][::-1], kinds[4:]
    x = walls.vert_x.numpy()[:, :2]
    at_side = np.isclose(x[walls.corner.numpy()[:, 1], 0], 1.0)
    assert at_side.sum() == 2 and np.array_equal(corners == 1, at_side)
    first = walls.piece_first.numpy()
    side = np.isclose(x[first, 0], 1.0) & np.isclose(x[first + 1, 0], 1.0)
    assert np.array_equal(pieces == 1, side) and side.sum() == 1
