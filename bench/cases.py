"""The benchmark cases: presets, the tether-segment scaling series, and tolerance variants.

A case is a name and a scenario. The scaling series changes only the segment count of
`descent-fast`'s lower tether (`train[1].segments`, the `Tether.segments` field of
flighttrain.scenario.schema); its damping is given as a damping ratio per segment, so
the strain-rate damping C = 2 zeta sqrt(EA rho_l) l0 follows the segment length.
"""

from flighttrain.scenario.load import load_scenario
from flighttrain.scenario.schema import Scenario, Tether

#: pointing-gust-paper is the flight the speed targets were set on (the paper's model,
#: ideal sensing); pointing-gust is the full model, a harder flight (docs/speed.md)
PRESETS = ("descent-fast", "descent-slow", "pointing-gust-paper", "pointing-gust")
SEGMENTS = (10, 20, 40, 80, 160)
#: the reference run of a case tightens every tolerance by this factor (see docs/speed.md)
REFERENCE_FACTOR = 1e-3
#: the scaling series' references: 1e-2 (a 160-segment run at 1e-9 takes many minutes);
#: at rtol 1e-8 descent-fast's own error is 6 % of that of rtol 1e-6 (docs/speed.md)
SERIES_REFERENCE_FACTOR = 1e-2


def with_solver(scenario: Scenario, **update: float) -> Scenario:
    """The scenario with some solver settings replaced."""
    return scenario.model_copy(update={"solver": scenario.solver.model_copy(update=update)})


def with_segments(scenario: Scenario, segments: int, tether: str = "tether") -> Scenario:
    """The scenario with the tether called `tether` cut into `segments` segments."""
    data = scenario.model_dump()
    names = [item["name"] for item in data["train"]]
    item = data["train"][names.index(tether)]
    assert item["type"] == "tether"
    item["segments"] = segments
    data["name"] = f"{scenario.name}-{segments}seg"
    return Scenario.model_validate(data)


def tightened(scenario: Scenario, factor: float) -> Scenario:
    """Every tolerance of the scenario multiplied by `factor` (the reference run)."""
    s = scenario.solver
    return with_solver(
        scenario,
        rtol=s.rtol * factor,
        atol_position=s.atol_position * factor,
        atol_velocity=s.atol_velocity * factor,
        atol_angle=s.atol_angle * factor,
    )


def series_name(segments: int) -> str:
    """Case name of the scaling series' member with this many segments."""
    return f"descent-fast-{segments}seg"


def case(name: str) -> tuple[Scenario, float]:
    """(scenario, reference tolerance factor) of a case named as `make bench` lists it."""
    if name in PRESETS:
        return load_scenario(name), REFERENCE_FACTOR
    for n in SEGMENTS:
        if name == series_name(n):
            return with_segments(load_scenario("descent-fast"), n), SERIES_REFERENCE_FACTOR
    raise KeyError(f"unknown case {name!r}; known: {', '.join(all_cases())}")


def all_cases() -> list[str]:
    """Every case of the suite, in order."""
    return [*PRESETS, *(series_name(n) for n in SEGMENTS)]


def first_tether(scenario: Scenario) -> str:
    """Name of the first link above the bottom body (its top segment's tension is
    compared)."""
    item = scenario.train[1]
    assert isinstance(item, Tether)
    return item.name
