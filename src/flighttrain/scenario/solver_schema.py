"""The `[solver]` section of a scenario: the integrator's settings (sim/integrator.py)."""

from typing import Annotated, Literal

from pydantic import Field

from flighttrain.scenario.types import Duration, Fraction, Rate, Strict, Time


class Solver(Strict):
    """Integration settings (CVODE BDF or ARKODE ESDIRK, sim/integrator.py)."""

    t_end: Duration  #: [s]
    output_rate: Rate = 50.0  #: samples per second [Hz]
    rtol: Fraction = 1e-6
    atol_position: Fraction = 1e-6  #: [m]
    atol_velocity: Fraction = 1e-6  #: [m/s]
    #: rigid gondola angles [rad] and rates [rad/s] (1e-9 rad = 0.2 milliarcsec)
    atol_angle: Fraction = 1e-9
    #: restart the integrator at every gust edge (and command step); false only to see
    #: what the step-size control pays without it (docs/wind.md)
    restart_at_jumps: bool = True
    max_step: Time = 0.0  #: [s]; 0 = unbounded
    #: BDF order limit. 2 (A-stable) suits lightly damped stiff modes such as a tether's
    #: ringing; orders 3-5 lose stability near the imaginary axis and there take far
    #: more steps, but are faster and more accurate where such modes are damped
    #: (docs/speed.md)
    max_order: Annotated[int, Field(ge=1, le=5)] = 2
    #: "bdf": CVODE's BDF (orders 1-max_order); "esdirk4", "esdirk5": ARKODE's L-stable
    #: ESDIRK methods of order 4 and 5 (they need SUNDIALS' ARKODE library); "radau5":
    #: Radau IIA of order 5, compiled with the project (docs/speed.md)
    method: Literal["bdf", "esdirk4", "esdirk5", "radau5"] = "bdf"
    #: a released part that nothing joins to the train any more is integrated as its own
    #: system (its own step size and Newton iteration); false: it stays in the train's
    #: coupled system, as one (docs/speed.md)
    detach_released: bool = True
    max_steps: Annotated[int, Field(ge=100)] = 50_000_000  #: whole run (a runaway guard)
