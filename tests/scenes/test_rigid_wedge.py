"""Rigid wedge at 30 m/s, coarse (dx = 7.5 mm), with the scene's particle shifting.

10° deadrise: the sampled force (eq 18, the face's wet points) is the push the water
received: its impulse within 5 % of the water's momentum, and within 2 % the impulse of the
face's reaction; the pressure peak at the height of Zhao & Faltinsen's (z_max/(V t) = 0.5556,
as tabulated by Iafrati 2013, Table 1) within 25 %; the density variation exceeds 1 %, as
the seed paper reports, and stays weakly compressible. 30° deadrise: the force the water
exerts on the face (the wall's reaction) within 15 % of the similarity solution
(scenes/_similarity.py, which reproduces Zhao & Faltinsen's 1993 peak,
tests/scenes/test_wedge_similarity.py), the peak pressure coefficient within 25 % of Zhao &
Faltinsen's Cp_max = 6.927 (at 10° the peak, Cp_max = 77.85, is a few mm wide and needs a
finer resolution), and the reaction's impulse within 2 % of the water's momentum. The keel
pressure at 10° within 8 % of the similarity solution's in the nearly incompressible limit
(c0 = 4000 m/s, coarse: dx = 15 mm).

The impact-load targets, at the same runs: F_y and the keel pressure within 5 % of the
similarity solution at every output instant from V t = 3 dx, for the sampled force and for
the wall's reaction, and the one within 5 % of the other on average; Cp_max within 10 % and
its height within 5 % of Zhao & Faltinsen's. Met: at 10°, the sampled force within 5 % of
the reaction. Not met, kept as strict xfails that fail the suite once they pass: the others,
at both deadrises (at 10° and the scene's c0 = 1000 m/s the water's compressibility lowers
force and keel pressure alike; at 30° the particles' pressures miss the spray root's peak,
which the wall's reaction carries; docs/scheme.md, Known limits)"""

from functools import cache

import pytest
from helpers import build_scene, run_to_end

from scenes import rigid_wedge

TARGETS = {  # the relative tolerance of each target
    "F_y_worst_over_similarity": 0.05,
    "F_y_reaction_worst_over_similarity": 0.05,
    "F_y_sampled_over_reaction": 0.05,
    "p_A_worst_over_similarity": 0.05,
    "cp_max_over_zhao_faltinsen": 0.10,
    "z_peak_over_zhao_faltinsen": 0.05,
}


@cache
def run(**overrides) -> tuple[dict, dict, dict]:
    """The run's series, metrics by name and parameters."""
    case = build_scene(rigid_wedge, threads=2, **overrides)  # the same on 1 thread
    series = run_to_end(case)
    return series, {m.name: m for m in case.metrics(series)}, case.params


def metrics_of(**overrides) -> dict:
    return run(**overrides)[1]


def check_target(deadrise_deg: float, name: str) -> None:
    metric = metrics_of(deadrise_deg=deadrise_deg)[name]
    assert abs(metric.value / metric.reference - 1.0) < TARGETS[name], metric.as_dict()


def test_the_sampled_force_is_the_water_s_push_at_10_degrees():
    metrics = metrics_of(deadrise_deg=10.0)
    assert metrics["z_peak_over_zhao_faltinsen"].passed, metrics["z_peak_over_zhao_faltinsen"]
    assert 0.01 < metrics["rho_dev_max"].value < 0.05
    momentum = metrics["impulse_over_sampled"]
    assert abs(momentum.value - 1.0) < 0.05, momentum.as_dict()


def test_sampled_force_target_at_10_degrees():
    check_target(10.0, "F_y_sampled_over_reaction")


def test_30_degree_wedge_against_the_similarity_solution():
    metrics = metrics_of(deadrise_deg=30.0)
    for name in ("F_y_reaction_over_similarity", "cp_max_over_zhao_faltinsen"):
        assert metrics[name].passed, metrics[name].as_dict()


@pytest.mark.parametrize("deadrise_deg", [10.0, 30.0])
def test_the_reaction_is_the_rate_of_the_water_s_momentum(deadrise_deg):
    """F_y_reaction is the force the face exerts on the water, so its impulse is the water's
    vertical momentum (conservation, fluxes.py) until the sound from the keel reaches a tank
    wall, whose push then adds to it: within 2 %, the reaction being each output row's last
    step and its impulse the trapezoids between the rows (20 µs)."""
    series, _, params = run(deadrise_deg=deadrise_deg)
    k, impulse = rigid_wedge.impulse_before_echo(params, series, "F_y_reaction")
    assert abs(-series["P_y"][k] / impulse - 1.0) < 0.02, (series["t"][k], series["P_y"][k],
                                                           impulse)


def test_keel_pressure_tends_to_the_similarity_solution_as_c0_grows():
    """The keel pressure of the 10° wedge against the similarity solution's Cp = 16.44
    (scenes/_similarity.py, Zhao & Faltinsen 1993's problem) in the nearly incompressible
    limit: c0 = 4000 m/s, the wetting front's Mach number (dc/dt)/c0 = 0.067; unshifted, to
    0.8 ms, dx = 15 mm, within 8 % and with density variations under 1 %. At the scene's
    1000 m/s the keel pressure falls short by compressibility (docs/scheme.md), hence the
    higher c0 here."""
    metrics = metrics_of(dx=0.015, c0=4000.0, shift=0.0, t_end=0.0008, tank_width=1.2,
                         tank_depth=1.0)
    keel = metrics["p_A_over_similarity"]
    assert abs(keel.value - 1.0) < 0.08, keel.as_dict()
    assert metrics["rho_dev_max"].value < 0.01, metrics["rho_dev_max"].as_dict()


@pytest.mark.xfail(strict=True, reason="compressibility and the spray root: docs/scheme.md")
@pytest.mark.parametrize(
    "deadrise_deg,name",
    [(10.0, name) for name in TARGETS if name != "F_y_sampled_over_reaction"]
    + [(30.0, name) for name in TARGETS],
)
def test_impact_load_target(deadrise_deg, name):
    check_target(deadrise_deg, name)
