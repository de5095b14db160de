"""Shared helpers for the validation suite: scenario builders and signal analysis.

The builders return plain dicts in the schema of `flighttrain.scenario.schema` so that a
test states every number it relies on. Reference constants below are copied from their
sources (MODEL.md sec. 10), never imported from the package under test.
"""

from typing import Any

import numpy as np
from numpy.typing import NDArray

from flighttrain.scenario.load import parse_scenario
from flighttrain.scenario.schema import Scenario

#: Standard gravity [m/s^2] (USSA 1976, NASA-TM-X-74335); the model's uniform gravity.
G0 = 9.80665
#: Universal gas constant [J/(kmol K)] (MODEL.md sec. 10).
R0 = 8314.46
#: Molar masses [kg/kmol] (MODEL.md sec. 10).
M_AIR = 28.9645
M_HE = 4.0026
M_H2 = 2.016
R_AIR = R0 / M_AIR
R_HE = R0 / M_HE

Item = dict[str, Any]


def point_mass(name: str = "bob", mass: float = 1.0, drag_area: float = 0.0) -> Item:
    """A point-mass body."""
    return {"type": "point_mass", "name": name, "mass": mass, "drag_area": drag_area}


def anchor(name: str = "anchor", velocity: tuple[float, float, float] = (0.0, 0.0, 0.0)) -> Item:
    """A fixed (or constant-velocity) anchor body."""
    return {"type": "anchor", "name": name, "velocity": list(velocity)}


def parachute(
    name: str = "parachute", mass: float = 1.0, radius: float = 2.0, drag_coefficient: float = 0.75
) -> Item:
    """A point-mass parachute with drag C_D pi R^2 and no apparent mass."""
    return {
        "type": "parachute",
        "name": name,
        "mass": mass,
        "radius": radius,
        "drag_coefficient": drag_coefficient,
    }


def balloon(
    name: str = "balloon",
    envelope_mass: float = 1.0,
    radius: float = 2.0,
    drag_coefficient: float = 0.4,
    shedding_coefficient: float = 0.0,
    added_mass_coefficient: float = 0.5,
) -> Item:
    """A pure-helium balloon of constant radius (a one-row inflation table)."""
    return {
        "type": "balloon",
        "name": name,
        "envelope_mass": envelope_mass,
        "inflation": {"kind": "radius", "times": [0.0], "values": [radius]},
        "lift_gas": "helium",
        "lift_gas_fraction": 1.0,
        "drag_coefficient": drag_coefficient,
        "shedding_coefficient": shedding_coefficient,
        "added_mass_coefficient": added_mass_coefficient,
    }


def tether(
    name: str = "tether",
    length: float = 1.0,
    segments: int = 1,
    linear_density: float = 1e-6,
    axial_stiffness: float = 1e4,
    damping_ratio: float = 0.0,
    damping: float | None = None,
    diameter: float = 0.0,
) -> Item:
    """A tether link; `damping` [N s] overrides `damping_ratio` when given."""
    out: Item = {
        "type": "tether",
        "name": name,
        "length": length,
        "segments": segments,
        "linear_density": linear_density,
        "axial_stiffness": axial_stiffness,
        "damping_ratio": damping_ratio,
        "diameter": diameter,
    }
    if damping is not None:
        out["damping"] = damping
    return out


def hanging_train(
    mass: float = 1.0,
    length: float = 1.0,
    segments: int = 1,
    linear_density: float = 1e-6,
    axial_stiffness: float = 1e4,
    damping_ratio: float = 0.0,
    damping: float | None = None,
) -> list[Item]:
    """point mass - tether - fixed anchor (bottom to top)."""
    return [
        point_mass("bob", mass),
        tether("tether", length, segments, linear_density, axial_stiffness, damping_ratio, damping),
        anchor("anchor"),
    ]


def scenario_dict(
    train: list[Item],
    *,
    altitude: float = 1000.0,
    velocity: tuple[float, float, float] | str = (0.0, 0.0, 0.0),
    tilt_deg: float = 0.0,
    t_end: float = 1.0,
    output_rate: float = 50.0,
    rtol: float = 1e-8,
    atol: float = 1e-9,
    release: Item | None = None,
    max_steps: int | None = None,
    name: str = "test",
) -> Item:
    """A complete scenario mapping on Earth."""
    solver: Item = {
        "t_end": t_end,
        "output_rate": output_rate,
        "rtol": rtol,
        "atol_position": atol,
        "atol_velocity": atol,
    }
    if max_steps is not None:
        solver["max_steps"] = max_steps
    data: Item = {
        "name": name,
        "environment": "earth",
        "train": train,
        "initial": {
            "altitude": altitude,
            "velocity": velocity if isinstance(velocity, str) else list(velocity),
            "tilt_deg": tilt_deg,
        },
        "solver": solver,
    }
    if release is not None:
        data["release"] = release
    return data


def make_scenario(train: list[Item], **kwargs: Any) -> Scenario:
    """`scenario_dict` validated into a Scenario."""
    return parse_scenario(scenario_dict(train, **kwargs))


def zero_crossings(t: NDArray[np.float64], u: NDArray[np.float64]) -> NDArray[np.float64]:
    """Times where u changes sign, located by linear interpolation between samples."""
    s = np.signbit(u)
    i = np.flatnonzero(s[:-1] != s[1:])
    return t[i] - u[i] * (t[i + 1] - t[i]) / (u[i + 1] - u[i])


def lumped_node_masses(
    end_mass: float, length: float, segments: int, linear_density: float
) -> NDArray[np.float64]:
    """Physical node masses of `hanging_train`, bottom to top (MODEL.md sec. 2 lumping).

    Each segment's mass is split half to each of its end nodes: the bottom body gets one
    half, interior nodes one whole segment, the anchor nothing that moves.
    """
    m_seg = linear_density * length / segments
    return np.array([end_mass + 0.5 * m_seg] + [m_seg] * (segments - 1) + [0.0])
