"""The elastic wedge's tank ("the smallest tank whose far boundaries do not change
the probes before 2.5 ms"): 1.8 m × 1.5 m (half model) with an absorbing floor and far side
(walls.py, fluxes.far_field_pair), against unbounded water, to 2.5 ms.

Unbounded water: a rigid 2.9 m × 2.7 m tank, whose first echo (the floor's) reaches the
keel at 2.7 ms, after the run's end, at c0 = ``C0`` (at the scene's 5350 m/s it would need
a tank 7 m deep). The absorbing boundaries' reflection of a wave (linear:
(cos θ − 1)/(cos θ + 1)) does not depend on c0, but their hold on the water's near field,
which sets the tank's size, does: with -m slow, at the scene's c0 the tank against one twice
as large is a strict xfail (w_B 3.2 %, F_y 2.8 %, p_A 3.4 % at 20 mm). Deviation: max |a − b|
over 0.5–2.5 ms over the reference's largest value for w_B; the relative L2 norm for the
face's pressures and their integral F_y (p_C's spray-root front arrives a sample apart, and
near the chine F_y differs between two runs by up to half a per cent at single samples,
which a maximum would add to the tank's part). At dx = 20 mm (10 mm with -m slow):

- the scene's tank (1.8 × 1.5, absorbing): w_B and F_y within 1 %, the pressures within
  ``PRESSURES``;
- a smaller one (1.2 × 1.0, absorbing) does change the probes, w_B and F_y by over 2 %: the
  water's near field (its incompressible part) reaches the boundaries;
- the scene's tank with rigid walls does too, w_B and p_A by over 3 %: the floor's echo
  of the initial wave reaches the keel at 1.45 ms."""

import numpy as np
import pytest
from helpers import build_scene, run_to_end

from scenes import elastic_wedge
from warpsph.app.params import defaults

T_END = 2.5e-3
C0 = 2000.0  # m/s: the sound speed at which the rigid 2.9 m × 2.7 m tank is unbounded water
SAME_INSTANT = 1e-6  # s: samples compared where both runs took one (well below their Δt)
SMOOTH = ("w_B",)  # max deviation under 1 %
PRESSURES = {"F_y": 0.01, "p_A": 0.015, "p_D": 0.04, "p_B": 0.04, "p_C": 0.04}  # relative L2


def run(dx: float, far_field: str, width: float, depth: float, c0: float = C0) -> dict:
    case = build_scene(elastic_wedge, threads=2, dx=dx, t_end=T_END, far_field=far_field,
                       tank_width=width, tank_depth=depth, c0=c0)
    series = run_to_end(case)
    case.stepper.close()
    return series


def deviations(a: dict, b: dict) -> dict[str, float]:
    """Per probe, a's deviation from b over 0.5–2.5 ms (the module's docstring), at the
    samples both runs took at the same instant: F_y and the pressures jump from one sample
    to the next near the chine, and an interpolation between a's samples would read that
    noise as a deviation."""
    t = b["t"]
    assert a["t"][-1] >= T_END and t[-1] >= T_END
    k = np.clip(np.searchsorted(a["t"], t), 1, len(a["t"]) - 1)
    k -= np.abs(a["t"][k - 1] - t) < np.abs(a["t"][k] - t)  # a's sample nearest to each of b's
    same = np.abs(a["t"][k] - t) < SAME_INSTANT
    sel = same & (t > 0.5e-3) & (t <= T_END)
    assert sel.sum() > 0.8 * ((t > 0.5e-3) & (t <= T_END)).sum()  # most instants compared
    out = {}
    for name in (*SMOOTH, *PRESSURES):
        x, y = a[name][k[sel]], b[name][sel]
        if name in SMOOTH:
            out[name] = float(np.abs(x - y).max() / np.abs(y).max())
        else:
            out[name] = float(np.sqrt(np.mean((x - y) ** 2) / np.mean(y**2)))
    return out


def assert_unchanged(dev: dict[str, float]) -> None:
    """The deviations within the module's tolerances."""
    for name in SMOOTH:
        assert dev[name] < 0.01, dev
    for name, tol in PRESSURES.items():
        assert dev[name] < tol, dev


def check_tank(dx: float) -> None:
    p = defaults(elastic_wedge)
    unbounded = run(dx, "rigid", 2.9, 2.7)
    assert_unchanged(deviations(run(dx, p["far_field"], p["tank_width"], p["tank_depth"]),
                                unbounded))
    smaller = deviations(run(dx, "absorbing", 1.2, 1.0), unbounded)
    assert smaller["w_B"] > 0.02 and smaller["F_y"] > 0.02, smaller  # too small a tank
    reflecting = deviations(run(dx, "rigid", p["tank_width"], p["tank_depth"]), unbounded)
    assert reflecting["w_B"] > 0.03 and reflecting["p_A"] > 0.03, reflecting


def test_the_tank_leaves_the_probes_as_in_unbounded_water():
    check_tank(0.02)


@pytest.mark.slow
def test_the_tank_leaves_the_probes_as_in_unbounded_water_at_10mm():
    check_tank(0.01)


@pytest.mark.slow
@pytest.mark.xfail(strict=True, reason="the near field at a high c0: docs/scheme.md, Known limits")
def test_the_tank_leaves_the_probes_as_a_larger_one_at_the_scenes_sound_speed():
    """At the scene's c0 the tank against an absorbing one twice as wide and deep, whose
    boundaries are twice as far: the same tolerances."""
    p = defaults(elastic_wedge)
    chosen = run(0.02, p["far_field"], p["tank_width"], p["tank_depth"], p["c0"])
    larger = run(0.02, p["far_field"], 2.0 * p["tank_width"], 2.0 * p["tank_depth"], p["c0"])
    assert_unchanged(deviations(chosen, larger))
