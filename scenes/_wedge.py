"""Pieces shared by the wedge-entry scenes (half model, keel on the symmetry plane x = 0,
keel touching the free surface y = 0 at t = 0, no gravity): their parameters, the fluid, the
boundary built around the wedge's wet face, pressure sensors and the face's load, Wagner's
rigid-wedge theory and the modified Logvinovich model, and a rigid wedge's metrics against
them and against the similarity solution (``scenes._similarity``)."""

from collections.abc import Callable

import numpy as np
from scipy.optimize import brentq

from scenes._common import water_column
from scenes._similarity import Similarity
from warpsph import (
    Metric,
    Param,
    PressureProbes,
    Simulation,
    TaitEOS,
    Wall,
    scheme_config,
    surface_force,
    wet_reaction_pressure,
)
from warpsph.app.params import POSITIVE

FRAME_HEIGHT = 0.3  # the rigid frame above the chine, m
SENSOR_SIZE = 0.005  # the paper's 5 mm pressure sensors
MACH = 0.1  # weak compressibility: the water's largest speed over its sound speed

Face = Callable[[float], tuple[np.ndarray, np.ndarray]]


def wedge_params(c0: float, speed: float = 30.0, deadrise_deg: float = 10.0,
                 panel_length: float = 0.6, n_nearest: int = 6) -> dict[str, Param]:
    """The parameters of a wedge entry: the wedge, the water's sound speed, the tank and the
    pressure probes, with the scene's defaults. The tank is unbounded water to 2.5 ms at
    c0 = 2000 m/s: the smallest whose absorbing floor and far side leave the probes as a
    rigid tank whose echo comes after the run does (``tests/scenes/test_wedge_tank.py``); in
    a smaller one the water's near field reaches the boundaries and raises the loads, and at
    a higher c0 it does so in this one too (docs/scheme.md, Known limits)."""
    return {
        "speed": Param(speed, "m/s", "constant entry speed of the wedge", valid=POSITIVE),
        "deadrise_deg": Param(deadrise_deg, "°", "deadrise angle of the wedge"),
        "panel_length": Param(panel_length, "m", "horizontal projection of a face, keel to chine"),
        "c0": Param(c0, "m/s", "sound speed of the water"),
        "tank_width": Param(1.8, "m", "width of the half model's tank"),
        "tank_depth": Param(1.5, "m", "depth of the water"),
        "far_field": Param("absorbing", "", "tank floor and far side: absorbing or rigid"),
        "n_nearest": Param(n_nearest, "", "particles a pressure probe averages over"),
    }


def jet_sound_speed(speed: float, deadrise_deg: float) -> float:
    """The sound speed that keeps the Mach number of the fastest water of the entry at
    ``MACH``, rounded to 10 m/s: Wagner's jet leaves the spray root at twice the wetting
    front's speed, 2 dc/dt with dc/dt = π V / (2 tan β) (Wagner 1932; Howison, Ockendon &
    Wilson 1991), far above the entry speed V at a small deadrise."""
    jet = 2.0 * wagner(speed, deadrise_deg, np.zeros(1))["c_dot"]
    return float(round(jet / MACH, -1))


def tank(params: dict) -> tuple[float, float]:
    """(width, depth) of the tank, rounded to whole particle spacings so that the water's
    lattice fills it exactly (its last rows at dx/2 from the walls)."""
    dx = params["dx"]
    return tuple(max(1, round(params[k] / dx)) * dx for k in ("tank_width", "tank_depth"))


def framing(params: dict):
    """The renders' view (``warpsph.app.render``): the wet face close up, following the wedge
    down, beside the tank up to 0.3 panel lengths above the chine; a panel of ``thickness``
    drawn as a band of it."""
    from warpsph.app.render import FaceCloseUp, box2

    width, depth = tank(params)
    length = params["panel_length"]
    rise = length * np.tan(np.radians(params["deadrise_deg"]))
    return FaceCloseUp(bounds=box2(0.0, width, -depth, rise + 0.3 * length), mirror=True,
                       face=[(0.0, 0.0), (length, rise)], speed=params["speed"],
                       thickness=params.get("thickness"), title="close-up: wet face and spray root")


def wedge_fluid(params: dict, device: str, threads: int) -> Simulation:
    """Water at rest filling the tank [0, width] × [−depth, 0]; walls set later."""
    eos = TaitEOS(c0=params["c0"])
    width, depth = tank(params)
    parts = water_column([0.0, -depth], [width, 0.0], params["dx"], eos, 0.0, device)
    return Simulation(parts, [], scheme_config(params, eos, 0.0), device=device, threads=threads)


def wedge_boundary(face: Face, params: dict) -> Wall:
    """One polyline, fluid on the left: the frame down to the chine, the wet face
    (``face(t)`` gives it keel → chine) back to the keel, the symmetry line down, the tank's
    floor and far side, absorbing (unbounded water at rest beyond them, ``walls.py``) where
    the scene's ``far_field`` is "absorbing", else rigid walls."""
    if params["far_field"] not in ("absorbing", "rigid"):
        raise ValueError(
            f"far_field must be 'absorbing' or 'rigid', got {params['far_field']!r}"
        )
    width, depth = tank(params)
    corners = np.array([(0.0, -depth), (width, -depth), (width, FRAME_HEIGHT)])

    def motion(t: float):
        pts, vel = face(t)
        pts, vel = pts[::-1], vel[::-1]
        p = np.vstack([pts[0] + (0.0, FRAME_HEIGHT), pts, corners])
        v = np.vstack([vel[:1], vel, np.zeros((len(corners), 2))])
        return p, v

    absorbing = (-2, -1) if params["far_field"] == "absorbing" else ()
    return Wall(motion(0.0)[0], motion=motion, name="wedge+tank", absorbing=absorbing)


def face_pressures(
    probes: PressureProbes, face_pts: np.ndarray, normals: np.ndarray, sensors: dict[str, float]
) -> tuple[np.ndarray, dict[str, float]]:
    """Pressures at the face points (``normals`` into the water) and, per sensor, the mean
    over a 5 mm sensor centred at horizontal distance x from the keel (clipped at the keel),
    at three points of the face; eq 18 at every wet point, in one sampling."""
    rel = face_pts[:, 0] - face_pts[0, 0]
    s = np.concatenate(
        [
            np.linspace(max(x - SENSOR_SIZE / 2, 0.0), x + SENSOR_SIZE / 2, 3)
            for x in sensors.values()
        ]
    )
    along = np.hstack([face_pts, normals])  # points and normals, interpolated together
    on_face, n_on_face = np.split(np.stack([np.interp(s, rel, c) for c in along.T], 1), 2, 1)
    n_on_face /= np.linalg.norm(n_on_face, axis=1, keepdims=True)
    p = probes.sample(np.vstack([face_pts, on_face]), np.vstack([normals, n_on_face]))
    means = p[len(face_pts) :].reshape(len(sensors), 3).mean(axis=1)
    return p[: len(face_pts)], {name: float(v) for name, v in zip(sensors, means, strict=True)}


def face_load(
    probes: PressureProbes, pts: np.ndarray, normals: np.ndarray, sensors: dict[str, float]
) -> tuple[np.ndarray, float, dict[str, float]]:
    """The pressures at the face points, the vertical force per unit span of the whole wedge
    (twice the half model's) and the sensors' pressures (``face_pressures``)."""
    p_face, p_sensors = face_pressures(probes, pts, normals, sensors)
    return p_face, 2.0 * float(surface_force(pts, normals, p_face)[1]), p_sensors


def wagner(speed: float, deadrise_deg: float, t: np.ndarray, rho0: float = 1000.0) -> dict:
    """Wagner (1932) for a rigid wedge at constant speed V: wetted half-width
    c = π V t / (2 tan β), keel pressure ρ V dc/dt, spray-root pressure ½ ρ (dc/dt)²,
    vertical force per unit span of the whole wedge F = π ρ V c dc/dt."""
    c_dot = np.pi * speed / (2.0 * np.tan(np.radians(deadrise_deg)))
    c = c_dot * np.asarray(t, float)
    return {
        "c": c,
        "c_dot": c_dot,
        "p_keel": rho0 * speed * c_dot,
        "p_root": 0.5 * rho0 * c_dot**2,
        "F_y": np.pi * rho0 * speed * c * c_dot,
    }


def mlm_pressure(
    speed: float, deadrise_deg: float, x: np.ndarray, t: float, rho0: float = 1000.0
) -> np.ndarray:
    """Face pressure of the modified Logvinovich model (Korobkin 2004) for a rigid wedge at
    constant speed V: Wagner's c(t) and potential φ = −V √(c² − x²), imposed on the wedge's
    face instead of the line y = 0, and the full Bernoulli pressure p = −ρ (φ_t + ½ |∇φ|²)
    there. With τ = tan β and g = V x / √(c² − x²) (the derivative of φ along x):

        p = ρ [V c ċ / √(c² − x²) + (½ V² − V τ g − ½ g²) / (1 + τ²)],   0 ≤ x < c."""
    tau = np.tan(np.radians(deadrise_deg))
    w = wagner(speed, deadrise_deg, t)
    c, c_dot = w["c"], w["c_dot"]
    x = np.asarray(x, float)
    root = np.sqrt(c * c - x * x)
    g = speed * x / root
    return rho0 * (speed * c * c_dot / root + (0.5 * speed**2 - speed * tau * g - 0.5 * g * g)
                   / (1.0 + tau * tau))


def mlm(speed: float, deadrise_deg: float, t: np.ndarray, rho0: float = 1000.0) -> dict:
    """The modified Logvinovich model's keel pressure ρ V ċ + ½ ρ V² / (1 + τ²) and vertical
    force per unit span of the whole wedge, ``mlm_pressure`` integrated where it is positive
    (x = c sin θ, θ < θ_m, k = ċ / V = π / (2 τ)):

        F = 2 ρ V² c [k θ_m + (sin θ_m − τ (1 − cos θ_m) − ½ ln(sec θ_m + tan θ_m)) / (1 + τ²)].

    0.90 of Wagner's force and 1.05 of its keel pressure at 10°, 0.76 and 1.14 at 30°."""
    tau = np.tan(np.radians(deadrise_deg))
    k = np.pi / (2.0 * tau)
    c = wagner(speed, deadrise_deg, t)["c"]
    # p / (ρ V²) at x = c sin θ does not depend on t: evaluate at t = 1 / (k V), c = 1
    th = brentq(
        lambda a: mlm_pressure(1.0, deadrise_deg, np.sin(a), 1.0 / k, 1.0), 0.0, 0.5 * np.pi - 1e-6
    )
    bracket = np.sin(th) - tau * (1.0 - np.cos(th)) - 0.5 * np.log(1.0 / np.cos(th) + np.tan(th))
    force = 2.0 * (k * th + bracket / (1.0 + tau * tau))
    return {
        "c": c,
        "p_keel": rho0 * speed**2 * (k + 0.5 / (1.0 + tau * tau)),
        "F_y": rho0 * speed**2 * c * force,
    }


def theory_metrics(series: dict, late: np.ndarray, speed: float, deadrise_deg: float
                   ) -> list[Metric]:
    """A rigid wedge's force and keel pressure, means over the instants ``late``, against
    Wagner's and the modified Logvinovich model's."""
    t, keel = series["t"], float(np.mean(series["p_A"][late]))
    theory, shape = wagner(speed, deadrise_deg, t), mlm(speed, deadrise_deg, t)
    return [
        Metric("F_y_over_wagner", float(np.mean(series["F_y"][late] / theory["F_y"][late])), 1.0,
               0.15, note="mean of F_y / (pi rho V c dc/dt) over the last 3/4 of the run"),
        Metric("F_y_over_mlm", float(np.mean(series["F_y"][late] / shape["F_y"][late])), 1.0,
               0.15, note="mean of F_y / the modified Logvinovich model's force, last 3/4 of "
               "the run"),
        Metric("p_A_over_mlm", keel / shape["p_keel"], 1.0, 0.25,
               note="keel pressure / (rho V dc/dt + rho V^2 / (2 (1 + tan^2 beta)))"),
        Metric("p_A_over_wagner", keel / theory["p_keel"], 1.0, 0.25,
               note="keel pressure / (rho V dc/dt)"),
    ]


FORCES = {"F_y": "the sampled pressures' force (eq 18)",
          "F_y_reaction": "the force the water exerts on the face (the wall's reaction)"}


def reaction_force(sim: Simulation, pts: np.ndarray, normals: np.ndarray) -> float:
    """The vertical force per unit span of the whole wedge that the water exerted on the
    face (points ``pts`` keel → chine, ``normals`` into the water) over the fluid's last
    step: the wall's reaction (``wet_reaction_pressure``; tracked by ``track_wet_walls``)."""
    return 2.0 * float(surface_force(pts, normals, wet_reaction_pressure(sim, pts, normals))[1])


def load_agreement(series: dict, resolved: np.ndarray, reaction: str) -> Metric:
    """The sampled force F_y (eq 18) over the wall's reaction ``series[reaction]``, mean over
    the instants ``resolved``: the two loads a structure may take, which agree within 5 %
    where the pressures of the particles at the wall are the pressure the wall exerts."""
    ratio = series["F_y"][resolved] / series[reaction][resolved]
    return Metric("F_y_sampled_over_reaction", float(np.mean(ratio)) if len(ratio) else
                  float("nan"), 1.0, 0.05, note="the sampled pressures' force (eq 18) over the "
                  "force the water exerts on the face (the wall's reaction), mean over V t >= 3 dx")


def worst(ratio: np.ndarray) -> float:
    """The ratio farthest from 1 (nan where there is none)."""
    return float(ratio[np.argmax(np.abs(ratio - 1.0))]) if len(ratio) else float("nan")


def similarity_metrics(exact: Similarity, series: dict, late: np.ndarray, resolved: np.ndarray,
                       speed: float, rho0: float) -> list[Metric]:
    """A rigid wedge's force, keel pressure and face Cp (``cp_rel_l2``), means over the
    instants ``late``, and the force and keel pressure at the instant of ``resolved`` farthest
    from it, against the similarity solution ``exact``."""
    t = series["t"]
    f_exact = exact.force_per_span(speed, t[late], rho0)
    p_exact = 0.5 * rho0 * speed**2 * exact.cp_keel
    each = "the instant farthest from the similarity solution, V t >= 3 dx"
    forces = [name for name in ("F_y", "F_y_reaction") if name in series]
    return [
        *(Metric(f"{name}_worst_over_similarity", worst(series[name][resolved]
                 / exact.force_per_span(speed, t[resolved], rho0)), 1.0, 0.05,
                 note=f"{FORCES[name]}; {each}") for name in forces),
        Metric("p_A_worst_over_similarity", worst(series["p_A"][resolved] / p_exact), 1.0, 0.05,
               note=each),
        *(Metric(f"{name}_over_similarity", float(np.mean(series[name][late] / f_exact)), 1.0,
                 0.15, note=f"{FORCES[name]}; mean over the last 3/4 of the run of its ratio to "
                 f"the similarity solution's {exact.force:.4g} rho V^3 t") for name in forces),
        Metric("p_A_over_similarity", float(np.mean(series["p_A"][late])) / p_exact, 1.0, 0.25,
               note=f"keel pressure / the similarity solution's Cp = {exact.cp_keel:.4g}"),
        Metric("cp_rel_l2_similarity", float(np.mean(series["cp_rel_l2"][late])), 0.0, 1.0,
               relative=False, informative=True, note="relative L2 of the face's Cp against "
               "the similarity solution's from the keel to its peak, mean over the last 3/4 of "
               "the run"),
    ]
