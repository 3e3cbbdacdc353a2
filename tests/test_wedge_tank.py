"""The elastic wedge's tank (1.8 m × 1.5 m, half model) against a 2.7 m × 2.2 m one (issue 4:
"the smallest tank whose far boundaries do not change the probes"), at dx = 10 mm.

Measured (reaction load, c0 = 2000 m/s): the initial wave's echo from the floor reaches the
keel at 1.45 ms (2.15 ms in the larger tank). Until then the probes agree to round-off.
After it, w_B is higher by 1.3 % to 1.8 ms and 3.4 % at 2.0 ms (4.1 % at 2.1 ms), so the
validation's w_B(1.5 ms), w_B(2.0 ms) and p_A(0.3–1.0 ms) move by 0.1 %, 3.4 % and 0 %.
p_A is 6–20 % higher from 1.45 ms on (0.4–1.1 MPa): the issue's "before 2.5 ms" is not met
for the keel pressure (strict xfail); it would take a tank of about 2.6 m × 2.6 m (2.3 times
the particles) or a non-reflecting boundary. The 0.9 m × 0.45 m tank's echoes do change w_B:
the comparison can tell."""

import numpy as np
import pytest
from helpers import build_scene, run_to_end

from scenes import elastic_wedge

ECHO = 1.4e-3  # s: before the floor's echo reaches the keel in the scene's tank


@pytest.fixture(scope="module")
def tanks():
    base = elastic_wedge.PARAMS
    runs = []
    for width, depth in ((base["tank_width"], base["tank_depth"]), (2.7, 2.2), (0.9, 0.45)):
        case = build_scene(elastic_wedge, threads=2, tank_width=width, tank_depth=depth)
        runs.append(run_to_end(case))
        case.stepper.close()
    return runs


def deviation(a, b, name, window):
    """max |a − b| over the window, over b's largest magnitude after 0.5 ms."""
    n = min(len(a["t"]), len(b["t"]))
    t = a["t"][:n]
    scale = np.abs(b[name][:n][t > 0.5e-3]).max()
    sel = (t > window[0]) & (t <= window[1])
    return np.abs(a[name][:n][sel] - b[name][:n][sel]).max() / scale


@pytest.mark.slow
def test_far_boundaries_leave_the_deflection_and_the_early_keel_pressure(tanks):
    chosen, larger, smaller = tanks
    t_end = chosen["t"][-1]
    assert deviation(chosen, larger, "w_B", (0.5e-3, t_end)) < 0.05  # measured 0.041
    assert deviation(chosen, larger, "p_A", (0.5e-3, ECHO)) < 0.01  # measured 0.000
    assert deviation(smaller, larger, "w_B", (0.5e-3, t_end)) > 0.05  # the test can tell


@pytest.mark.slow
@pytest.mark.xfail(strict=True, reason=(
    "known gap: the floor's echo reaches the keel at 1.45 ms in the 1.8 × 1.5 m tank and "
    "raises p_A by 6–20 % (docstring)"))
def test_far_boundaries_leave_the_keel_pressure_to_the_end(tanks):
    chosen, larger, _ = tanks
    assert deviation(chosen, larger, "p_A", (ECHO, chosen["t"][-1])) < 0.05
