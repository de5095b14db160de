"""The methods beside BDF (solver.method: ARKODE's ESDIRKs, the compiled Radau IIA(5))
on flight trains, against mechanics.

The same outside numbers as tests/sim/test_validation.py asks of BDF: a pendulum's
period against 2 pi sqrt(l / g) (1 + theta0^2 / 16), and the mechanical energy of an
undamped swinging, bouncing line conserved to the integration's error, that error
falling with rtol at the method's order (a non-conservative model error would not).
The ESDIRKs are skipped where ARKODE's library is absent; CI installs it.
"""

import math

import numpy as np
import pytest
from test_validation import _energy

import flighttrain
from conftest import G0, hanging_train, lumped_node_masses, make_scenario, zero_crossings
from flighttrain.sim import arkode

_needs_arkode = pytest.mark.skipif(not arkode.available(), reason="no ARKODE library here")
METHODS = [pytest.param(m, marks=_needs_arkode) for m in ("esdirk4", "esdirk5")] + ["radau5"]
#: the words of the `integrator` attribute that name each method
NAMED = {"esdirk4": "ARKODE", "esdirk5": "ARKODE", "radau5": "Radau IIA"}


def _with_method(scenario, method: str):  # type: ignore[no-untyped-def]
    return scenario.model_copy(
        update={"solver": scenario.solver.model_copy(update={"method": method})}
    )


@pytest.mark.parametrize("method", METHODS)
def test_pendulum_period(method: str) -> None:
    length, m, ea, tilt = 10.0, 1.0, 1e6, 2.0
    damping = math.sqrt(ea / length * m) * length / 4  # the stretch bounce damped, as there
    train = hanging_train(m, length, 4, 1e-4, ea, damping=damping)
    period0 = 2 * math.pi * math.sqrt(length / G0)
    # rtol 1e-6 (atol 1e-7) is far inside the 1 % asked of the period; at the default
    # 1e-8 the stiff stretch bounce of the 0.25-g line nodes took ESDIRK4 2.8 M rhs
    # (19 s), ESDIRK5 81 s
    sc = make_scenario(
        train, tilt_deg=tilt, t_end=4.2 * period0, output_rate=50.0, rtol=1e-6, atol=1e-7
    )
    ds = flighttrain.simulate(_with_method(sc, method))
    assert ds.attrs["status"] == "complete", ds.attrs["message"]
    assert NAMED[method] in ds.attrs["integrator"]
    pos = ds.node_position.values
    crossings = zero_crossings(ds.time.values, pos[:, 0, 0] - pos[0, -1, 0])
    period = 2 * np.mean(np.diff(crossings))
    expected = period0 * (1 + math.radians(tilt) ** 2 / 16)
    assert period == pytest.approx(expected, rel=1e-2)


@pytest.mark.parametrize("method", METHODS)
def test_energy_conserved_and_converging(method: str) -> None:
    m, length, rho_l, ea = 1.0, 2.0, 0.01, 200.0
    train = hanging_train(m, length, 1, rho_l, ea, damping_ratio=0.0)
    masses = lumped_node_masses(m, length, 1, rho_l)
    drifts = {}
    for rtol in (1e-8, 1e-10):
        sc = make_scenario(
            train, velocity=(0.5, 0.3, 0.0), tilt_deg=30.0, t_end=10.0, output_rate=100.0,
            rtol=rtol, atol=0.1 * rtol,
        )  # fmt: skip
        ds = flighttrain.simulate(_with_method(sc, method))
        assert ds.attrs["status"] == "complete", ds.attrs["message"]
        energy = _energy(ds, masses, ea, length)
        drift = np.abs(energy - energy[0]).max() / (m * G0 * length)
        assert drift < rtol * ds.attrs["steps"], f"rtol={rtol:g}: drift {drift:.2e}"
        drifts[rtol] = drift
    # as BDF is asked in tests/sim/test_validation.py: 100 times tighter, 20 times less
    assert drifts[1e-10] < drifts[1e-8] / 20.0, drifts
