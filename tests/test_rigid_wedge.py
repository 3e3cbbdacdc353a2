"""Rigid wedge at 30 m/s (issue 4), coarse (dx = 7.5 mm).

10° deadrise: vertical force per unit span within 15 % of Wagner's F = π ρ V c dc/dt
(shared/reference/README.md); the pressure peak at the height of the similarity solution of
Zhao & Faltinsen (1993; z_max/(V t) = 0.5556, as tabulated by Iafrati 2013, Table 1) within
25 %; the density variation exceeds 1 %, as the seed paper reports, and stays weakly
compressible. 30° deadrise: the peak pressure coefficient within 25 % of the similarity
solution's Cp_max = 6.927 (at 10° the peak, Cp_max = 77.85, is a few mm wide and needs a
finer resolution). At both angles the force within 15 % of the modified Logvinovich model
(Korobkin 2004; scenes/_wedge.py), which keeps the body-shape terms Wagner drops (0.90 and
0.76 of Wagner's force at 10° and 30°). The similarity solution's own force coefficient is
not stored in the project. With particle shifting on (`shift`), the load is checked against
the water's momentum."""

from helpers import build_scene, run_to_end

from scenes import rigid_wedge


def metrics_of(**overrides) -> dict:
    case = build_scene(rigid_wedge, **overrides)
    series = run_to_end(case)
    return {m.name: m for m in case.metrics(series)}


def test_rigid_wedge_force_against_wagner():
    metrics = metrics_of()
    for name in ("F_y_over_wagner", "F_y_over_mlm", "z_peak_over_zhao_faltinsen"):
        assert metrics[name].passed, metrics[name].as_dict()
    assert 0.01 < metrics["rho_dev_max"].value < 0.05


def test_30_degree_wedge_peak_pressure_against_zhao_faltinsen():
    metrics = metrics_of(deadrise_deg=30.0)
    for name in ("cp_max_over_zhao_faltinsen", "F_y_over_mlm"):
        assert metrics[name].passed, metrics[name].as_dict()


def test_shifting_makes_the_wall_load_consistent_with_the_water_momentum():
    """With particle shifting (warpsph/shifting.py) the face's first row carries no excess
    pressure, and the water's momentum comes closer to the impulse of the sampled force
    (exact consistency: 1). Measured at 10°: 0.807 with shifting, 0.731 without; the force
    stays within 15 % of the modified Logvinovich model (0.936)."""
    metrics = metrics_of(shift=0.05)
    assert metrics["impulse_over_sampled"].value > 0.78, metrics["impulse_over_sampled"]
    assert metrics["F_y_over_mlm"].passed, metrics["F_y_over_mlm"].as_dict()
