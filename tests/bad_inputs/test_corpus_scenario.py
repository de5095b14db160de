"""The corpus, scenarios: non-finite and absurd numbers, coerced types, misspelt keys,
values out of their documented ranges (docs/scenario.md, "Ranges"), inconsistent trains
and runs that would outgrow the memory, and bad files. Each is refused by `flighttrain
run` with exit 2 and one line before anything is written: every other case runs into an
existing output folder with --overwrite, which must stay exactly as it was."""

from pathlib import Path

import pytest

from bad_inputs.harness import KEEP, Case, check_refused, edit
from flighttrain.scenario.load import preset_text

DESCENT = edit(preset_text("descent-fast"), ("t_end = 200.0", "t_end = 0.5"))
POINTING = edit(preset_text("pointing-gust-ideal"), ("t_end = 30.0", "t_end = 0.5"))
DEPLOY = edit(preset_text("mars-deployment"), ("t_end = 1500.0", "t_end = 0.5"))
PULL = edit(preset_text("ripstitch-pull"), ("t_end = 40.0", "t_end = 0.5"))

D_MASS = ("mass = 5.0", "mass = {}")
D_LEN = ("length = 20.0", "length = {}")
D_SEG = ("segments = 20", "segments = {}")
D_ALT = ("altitude = 1000.0", "altitude = {}")
D_TEND = ("t_end = 0.5", "t_end = {}")
GUST = "\n[[wind.gusts]]\nspeed = 5.0\nduration = 1.0\n"
TURB = "\n[wind.turbulence]\nsigma = [1.0]\ncorrelation_time = [5.0]\n"


def sub(pattern: tuple[str, str], value: str) -> tuple[str, str]:
    return pattern[0], pattern[1].format(value)


def at(text: str, anchor: str, extra: str) -> str:
    """`extra` lines inserted right after the line `anchor`."""
    return edit(text, (anchor, anchor + "\n" + extra))


def top(text: str, extra: str) -> str:
    """`extra` (top-level keys) before the first table."""
    return edit(text, ("[[train]]", extra + "\n[[train]]"))


#: name -> (scenario text, pieces of the one line)
CASES: dict[str, tuple[str, tuple[str, ...]]] = {
    # --- non-finite numbers, every kind of field -------------------------------------------
    "mass-inf": (edit(DESCENT, sub(D_MASS, "inf")), ("train[0].mass = inf", "finite")),
    "mass-nan": (edit(DESCENT, sub(D_MASS, "nan")), ("train[0].mass = nan", "finite")),
    "drag-area-minus-inf": (
        edit(DESCENT, ("drag_area = 0.1", "drag_area = -inf")),
        ("train[0].drag_area = -inf",),
    ),
    "length-inf": (edit(DESCENT, sub(D_LEN, "inf")), ("train[1].length = inf", "finite")),
    "segments-inf": (edit(DESCENT, sub(D_SEG, "inf")), ("train[1].segments = inf", "integer")),
    "linear-density-nan": (
        edit(DESCENT, ("linear_density = 0.0015", "linear_density = nan")),
        ("train[1].linear_density = nan",),
    ),
    "EA-inf": (
        edit(DESCENT, ("axial_stiffness = 66000.0", "axial_stiffness = inf")),
        ("train[1].axial_stiffness = inf",),
    ),
    "damping-ratio-nan": (
        edit(DESCENT, ("damping_ratio = 0.02", "damping_ratio = nan")),
        ("train[1].damping_ratio = nan",),
    ),
    "diameter-inf": (
        edit(DESCENT, ("diameter = 0.0015", "diameter = inf")),
        ("train[1].diameter = inf",),
    ),
    "envelope-mass-inf": (
        edit(DESCENT, ("envelope_mass = 20.0", "envelope_mass = inf")),
        ("train[2].envelope_mass = inf",),
    ),
    "balloon-cd-nan": (
        edit(DESCENT, ("drag_coefficient = 0.4", "drag_coefficient = nan")),
        ("train[2].drag_coefficient = nan",),
    ),
    "inflation-value-inf": (
        edit(DESCENT, ("values = [6.435e-7, 4.816]", "values = [6.435e-7, inf]")),
        ("train[2].inflation.values[1] = inf",),
    ),
    "inflation-time-inf": (
        edit(DESCENT, ("times = [0.0, 5.0]", "times = [0.0, inf]")),
        ("train[2].inflation.times[1] = inf",),
    ),
    "parachute-radius-inf": (
        edit(DESCENT, ("radius = 2.0", "radius = inf")),
        ("train[4].radius = inf",),
    ),
    "parachute-cd-nan": (
        edit(DESCENT, ("drag_coefficient = 0.75", "drag_coefficient = nan")),
        ("train[4].drag_coefficient = nan",),
    ),
    "altitude-inf": (edit(DESCENT, sub(D_ALT, "inf")), ("initial.altitude = inf", "finite")),
    "altitude-nan": (edit(DESCENT, sub(D_ALT, "nan")), ("initial.altitude = nan",)),
    "tilt-inf": (at(DESCENT, "altitude = 1000.0", "tilt_deg = inf"), ("initial.tilt_deg = inf",)),
    "velocity-nan": (
        edit(DESCENT, ('velocity = "terminal"', "velocity = [0.0, 0.0, nan]")),
        ("initial.velocity[2] = nan",),
    ),
    "t-end-inf": (edit(DESCENT, sub(D_TEND, "inf")), ("solver.t_end = inf",)),
    "output-rate-inf": (
        edit(DESCENT, ("output_rate = 50.0", "output_rate = inf")),
        ("solver.output_rate = inf",),
    ),
    "rtol-nan": (edit(DESCENT, ("rtol = 1e-6", "rtol = nan")), ("solver.rtol = nan",)),
    "atol-inf": (
        edit(DESCENT, ("atol_position = 1e-6", "atol_position = inf")),
        ("solver.atol_position = inf",),
    ),
    "atol-velocity-nan": (
        edit(DESCENT, ("atol_velocity = 1e-6", "atol_velocity = nan")),
        ("solver.atol_velocity = nan",),
    ),
    "max-step-inf": (at(DESCENT, "t_end = 0.5", "max_step = inf"), ("solver.max_step = inf",)),
    "ground-nan": (top(DESCENT, "ground_altitude = nan"), ("ground_altitude = nan",)),
    "wind-speed-inf": (
        DESCENT + "\n[wind.mean]\nspeed = inf\n",
        ("wind.mean.speed = inf", "finite"),
    ),
    "wind-direction-nan": (
        DESCENT + "\n[wind.mean]\nspeed = 3.0\ndirection_deg = nan\n",
        ("wind.mean.direction_deg = nan",),
    ),
    "gust-speed-inf": (
        DESCENT + GUST.replace("speed = 5.0", "speed = inf"),
        ("wind.gusts[0].speed = inf",),
    ),
    "gust-duration-inf": (
        DESCENT + GUST.replace("duration = 1.0", "duration = inf"),
        ("wind.gusts[0].duration = inf",),
    ),
    "gust-direction-inf": (
        DESCENT + GUST + "direction = [inf, 0.0, 0.0]\n",
        ("wind.gusts[0].direction[0] = inf",),
    ),
    "turbulence-sigma-nan": (
        DESCENT + TURB.replace("[1.0]", "[nan]"),
        ("wind.turbulence.sigma[0] = nan",),
    ),
    "superheat-inf": (
        at(DESCENT, 'lift_gas = "helium"', "superheat = inf"),
        ("train[2].superheat = inf",),
    ),
    "arm-tension-inf": (
        at(DESCENT, 'link = "riser"', "arm_tension = inf"),
        ("release.arm_tension = inf",),
    ),
    "inertia-inf": (
        edit(POINTING, ("[[1.0, 0.0, 0.0]", "[[inf, 0.0, 0.0]")),
        ("train[0].inertia[0][0] = inf",),
    ),
    "attach-nan": (
        edit(POINTING, ("attach = [0.0, 0.0, 0.3]", "attach = [0.0, nan, 0.3]")),
        ("train[0].attach[1] = nan",),
    ),
    "wheel-torque-inf": (
        at(
            POINTING,
            "drag_area = 0.25             # a 0.5-m box, C_D about 1.05",
            "wheels = { torque_limit = inf }",
        ),
        ("train[0].wheels.torque_limit = inf",),
    ),
    "control-frequency-nan": (
        edit(POINTING, ("frequency_hz = 1.0", "frequency_hz = nan")),
        ("control.wheels.frequency_hz = nan",),
    ),
    "command-elevation-inf": (
        edit(POINTING, ("elevation_deg = -10.0", "elevation_deg = -inf")),
        ("control.command.elevation_deg = -inf",),
    ),
    "gyro-noise-nan": (
        POINTING + "\n[control.estimator]\ngyro_noise = nan\n",
        ("control.estimator.gyro_noise = nan",),
    ),
    "camera-mass-inf": (
        edit(POINTING, ("mass = 0.3                   # paper", "mass = inf")),
        ("train[0].camera.mass = inf",),
    ),
    "camera-hinge-nan": (
        edit(POINTING, ("hinge = [0.0, 0.0, -0.25]", "hinge = [0.0, 0.0, nan]")),
        ("train[0].camera.hinge[2] = nan",),
    ),
    "ripstitch-f-max-inf": (
        edit(PULL, ("f_max = 5000.0", "f_max = inf")),
        ("train[1].f_max = inf",),
    ),
    "anchor-velocity-nan": (
        edit(PULL, ("velocity = [0.0, 0.0, -0.05]", "velocity = [0.0, 0.0, nan]")),
        ("train[0].velocity[2] = nan",),
    ),
    "condition-value-inf": (
        edit(DEPLOY, ("value = 36.0", "value = inf")),
        ("timeline[0].conditions[0].value = inf",),
    ),
    # --- types are not coerced -------------------------------------------------------------
    "mass-string": (edit(DESCENT, sub(D_MASS, '"5"')), ("train[0].mass = '5'", "valid number")),
    "mass-bool": (edit(DESCENT, sub(D_MASS, "true")), ("train[0].mass = True", "valid number")),
    "segments-string": (
        edit(DESCENT, sub(D_SEG, '"20"')),
        ("train[1].segments = '20'", "valid integer"),
    ),
    "segments-float": (
        edit(DESCENT, sub(D_SEG, "20.0")),
        ("train[1].segments = 20.0", "valid integer"),
    ),
    "length-with-unit": (edit(DESCENT, sub(D_LEN, '"20 m"')), ("train[1].length = '20 m'",)),
    "fraction-string": (
        edit(DESCENT, ("lift_gas_fraction = 1.0", 'lift_gas_fraction = "1"')),
        ("train[2].lift_gas_fraction = '1'",),
    ),
    "altitude-string": (
        edit(DESCENT, sub(D_ALT, '"1000"')),
        ("initial.altitude = '1000'", "valid number or 'float'"),
    ),
    "velocity-word": (
        edit(DESCENT, ('velocity = "terminal"', 'velocity = "fast"')),
        ("initial.velocity = 'fast'", "'terminal'"),
    ),
    "velocity-two-numbers": (
        edit(DESCENT, ('velocity = "terminal"', "velocity = [0.0, -5.0]")),
        ("initial.velocity = [0.0, -5.0]", "3 numbers"),
    ),
    "environment-number": (
        edit(DESCENT, ('environment = "earth"', "environment = 5")),
        ("environment = 5", "valid string"),
    ),
    "name-number": (
        edit(DESCENT, ('name = "descent-fast"', "name = 42")),
        ("name = 42", "valid string"),
    ),
    "train-a-number": (
        'name = "x"\ntrain = 5\n[initial]\naltitude = 10.0\n[solver]\nt_end = 1.0\n',
        ("train = 5", "array"),
    ),
    "restart-flag-string": (
        at(DESCENT, "t_end = 0.5", 'restart_at_jumps = "yes"'),
        ("solver.restart_at_jumps = 'yes'", "valid boolean"),
    ),
    "release-flag-integer": (
        at(DESCENT, 'link = "riser"', "on_altitude = 1"),
        ("release.on_altitude = 1", "valid boolean"),
    ),
    "release-a-string": (
        top(edit(DESCENT, ('[release]\nlink = "riser"', "")), 'release = "riser"'),
        ("release = 'riser'", "table"),
    ),
    "max-order-float": (
        at(DESCENT, "t_end = 0.5", "max_order = 2.0"),
        ("solver.max_order = 2.0", "valid integer"),
    ),
    "inflation-kind-number": (
        edit(DESCENT, ('kind = "gas_mass"', "kind = 1")),
        ("train[2].inflation.kind = 1",),
    ),
    "seed-float": (
        DESCENT + TURB + "seed = 1.5\n",
        ("wind.turbulence.seed = 1.5", "valid integer"),
    ),
    # --- misspelt keys, named with the closest valid one -----------------------------------
    "lenght": (
        edit(DESCENT, ("length = 20.0", "lenght = 20.0")),
        ("train[1].lenght: unknown field", "did you mean 'length'"),
    ),
    "solvr": (
        edit(DESCENT, ("[solver]", "[solvr]")),
        ("solvr: unknown table", "did you mean 'solver'"),
    ),
    "altitdue": (
        edit(DESCENT, ("altitude = 1000.0", "altitdue = 1000.0")),
        ("initial.altitdue", "did you mean 'altitude'"),
    ),
    "mas": (edit(DESCENT, ("mass = 5.0", "mas = 5.0")), ("train[0].mas", "did you mean 'mass'")),
    "segmnets": (
        edit(DESCENT, ("segments = 20", "segmnets = 20")),
        ("train[1].segmnets", "did you mean 'segments'"),
    ),
    "envronment": (
        edit(DESCENT, ('environment = "earth"', 'envronment = "earth"')),
        ("envronment", "did you mean 'environment'"),
    ),
    "t-ned": (
        edit(DESCENT, ("t_end = 0.5", "t_ned = 0.5")),
        ("solver.t_ned", "did you mean 't_end'"),
    ),
    "inital": (
        edit(DESCENT, ("[initial]", "[inital]")),
        ("inital: unknown table", "did you mean 'initial'"),
    ),
    "lift-gaz": (
        edit(DESCENT, ('lift_gas = "helium"', 'lift_gaz = "helium"')),
        ("train[2].lift_gaz", "did you mean 'lift_gas'"),
    ),
    "drag-coefficent": (
        edit(DESCENT, ("drag_coefficient = 0.75", "drag_coefficent = 0.75")),
        ("train[4].drag_coefficent", "did you mean 'drag_coefficient'"),
    ),
    "type-tehter": (
        edit(DESCENT, ('type = "tether"', 'type = "tehter"')),
        ("train[1].type = 'tehter'", "did you mean 'tether'"),
    ),
    "type-ballon": (
        edit(DESCENT, ('type = "balloon"', 'type = "ballon"')),
        ("train[2].type = 'ballon'", "did you mean 'balloon'"),
    ),
    "kind-gas-mass-hyphen": (
        edit(DESCENT, ('kind = "gas_mass"', 'kind = "gas-mass"')),
        ("train[2].inflation.kind = 'gas-mass'", "'radius' or 'gas_mass'"),
    ),
    "lift-gas-helum": (
        edit(DESCENT, ('lift_gas = "helium"', 'lift_gas = "helum"')),
        ("train[2].lift_gas = 'helum'", "'helium' or 'hydrogen'"),
    ),
    "release-link-rizer": (
        edit(DESCENT, ('link = "riser"', 'link = "rizer"')),
        ("release.link = 'rizer'", "names no item"),
    ),
    "wheel-key-in-camera": (
        edit(POINTING, ("hinge = [0.0, 0.0, -0.25]", "hindge = [0.0, 0.0, -0.25]")),
        ("train[0].camera.hindge", "did you mean 'hinge'"),
    ),
    "gust-key": (
        DESCENT + GUST + "strat = 1.0\n",
        ("wind.gusts[0].strat", "did you mean 'start'"),
    ),
    # --- out of the documented ranges ------------------------------------------------------
    "mass-negative": (
        edit(DESCENT, sub(D_MASS, "-5.0")),
        ("train[0].mass = -5.0", "greater than 0"),
    ),
    "mass-zero": (edit(DESCENT, sub(D_MASS, "0.0")), ("train[0].mass = 0.0",)),
    "mass-huge": (edit(DESCENT, sub(D_MASS, "1e9")), ("train[0].mass = 1000000000.0", "less than")),
    "length-zero": (edit(DESCENT, sub(D_LEN, "0.0")), ("train[1].length = 0.0",)),
    "length-huge": (edit(DESCENT, sub(D_LEN, "1e6")), ("train[1].length = 1000000.0", "less than")),
    "segments-zero": (edit(DESCENT, sub(D_SEG, "0")), ("train[1].segments = 0",)),
    "segments-many": (
        edit(DESCENT, sub(D_SEG, "5000")),
        ("train[1].segments = 5000", "less than or equal to 2000"),
    ),
    "rtol-above-one": (edit(DESCENT, ("rtol = 1e-6", "rtol = 1.5")), ("solver.rtol = 1.5",)),
    "rtol-zero": (edit(DESCENT, ("rtol = 1e-6", "rtol = 0.0")), ("solver.rtol = 0.0",)),
    "atol-two": (
        edit(DESCENT, ("atol_position = 1e-6", "atol_position = 2.0")),
        ("solver.atol_position = 2.0", "less than 1"),
    ),
    "fraction-above-one": (
        edit(DESCENT, ("lift_gas_fraction = 1.0", "lift_gas_fraction = 1.5")),
        ("train[2].lift_gas_fraction = 1.5",),
    ),
    "tilt-400": (
        at(DESCENT, "altitude = 1000.0", "tilt_deg = 400.0"),
        ("initial.tilt_deg = 400.0", "less than or equal to 180"),
    ),
    "output-rate-zero": (
        edit(DESCENT, ("output_rate = 50.0", "output_rate = 0.0")),
        ("solver.output_rate = 0.0",),
    ),
    "t-end-negative": (edit(DESCENT, sub(D_TEND, "-1.0")), ("solver.t_end = -1.0",)),
    "t-end-zero": (edit(DESCENT, sub(D_TEND, "0.0")), ("solver.t_end = 0.0",)),
    "t-end-1e8": (edit(DESCENT, sub(D_TEND, "1e8")), ("solver.t_end = 100000000.0", "less than")),
    "damping-ratio-negative": (
        edit(DESCENT, ("damping_ratio = 0.02", "damping_ratio = -0.1")),
        ("train[1].damping_ratio = -0.1",),
    ),
    "strouhal-zero": (
        edit(DESCENT, ("strouhal = 0.2", "strouhal = 0.0")),
        ("train[2].strouhal = 0.0",),
    ),
    "wind-5-km-s": (
        DESCENT + "\n[wind.mean]\nspeed = 5000.0\n",
        ("wind.mean.speed = 5000.0", "less than or equal to 1000"),
    ),
    "gust-duration-zero": (
        DESCENT + GUST.replace("duration = 1.0", "duration = 0.0"),
        ("wind.gusts[0].duration = 0.0",),
    ),
    "direction-720": (
        DESCENT + "\n[wind.mean]\nspeed = 3.0\ndirection_deg = 720.0\n",
        ("wind.mean.direction_deg = 720.0", "less than or equal to 360"),
    ),
    "superheat-5000": (
        at(DESCENT, 'lift_gas = "helium"', "superheat = 5000.0"),
        ("train[2].superheat = 5000.0",),
    ),
    "elevation-below-nadir": (
        edit(POINTING, ("elevation_deg = -10.0", "elevation_deg = -100.0")),
        ("control.command.elevation_deg = -100.0", "greater than or equal to -90"),
    ),
    "max-order-7": (
        at(DESCENT, "t_end = 0.5", "max_order = 7"),
        ("solver.max_order = 7", "less than or equal to 5"),
    ),
    "max-steps-10": (
        at(DESCENT, "t_end = 0.5", "max_steps = 10"),
        ("solver.max_steps = 10", "greater than or equal to 100"),
    ),
    "parachute-radius-5-km": (
        edit(DESCENT, ("radius = 2.0", "radius = 5000.0")),
        ("train[4].radius = 5000.0",),
    ),
    "turbulence-seed-negative": (
        DESCENT + TURB + "seed = -1\n",
        ("wind.turbulence.seed = -1", "greater than or equal to 0"),
    ),
    "estimator-seed-negative": (
        POINTING + "\n[control.estimator]\nseed = -3\n",
        ("control.estimator.seed = -3",),
    ),
    "filter-gain-two": (
        POINTING + "\n[control.estimator]\nfilter_gain = 2.0\n",
        ("control.estimator.filter_gain = 2.0",),
    ),
    # --- inconsistent across fields, or the run would not fit --------------------------------
    "start-above-the-atmosphere": (
        edit(DESCENT, sub(D_ALT, "100000.0")),
        ("initial.altitude = 100000 m", "outside", "[-5000, 81020] m"),
    ),
    "start-below-the-ground": (
        edit(DESCENT, sub(D_ALT, "-100.0")),
        ("initial.altitude = -100 m", "above ground_altitude = 0 m"),
    ),
    "ground-above-the-train": (
        top(DESCENT, "ground_altitude = 2000.0"),
        ("initial.altitude = 1000 m", "above ground_altitude = 2000 m"),
    ),
    "ground-outside-the-table": (
        top(DESCENT, "ground_altitude = -10000.0"),
        ("ground_altitude = -10000 m", "outside"),
    ),
    "train-longer-than-the-table": (
        edit(DESCENT, sub(D_LEN, "90000.0")),
        ("train: starting at initial.altitude = 1000 m", "top body is at 91002 m", "outside"),
    ),
    "tilted-into-the-ground": (
        at(edit(DESCENT, sub(D_ALT, "10.0")), "altitude = 10.0", "tilt_deg = 180.0"),
        ("top body starts at -12 m", "below ground_altitude = 0 m"),
    ),
    "mars-start-above-its-table": (
        edit(DEPLOY, ("altitude = 9960.0", "altitude = 60000.0")),
        ("initial.altitude = 60000 m", "'mars'", "[-9000, 50000] m"),
    ),
    "t-end-far-too-long": (
        edit(DESCENT, sub(D_TEND, "1e7")),
        ("solver.t_end = 1e+07 s", "needs about", "TB", "half of this machine's memory"),
    ),
    "output-rate-far-too-high": (
        edit(DESCENT, ("output_rate = 50.0", "output_rate = 1e6"), sub(D_TEND, "2000.0")),
        ("solver.output_rate = 1e+06 Hz", "needs about"),
    ),
    "segments-times-duration": (
        edit(DESCENT, sub(D_SEG, "2000"), sub(D_TEND, "1e5")),
        ("solver.t_end = 100000 s", "2003 nodes", "needs about"),
    ),
    "turbulence-step-tiny": (
        DESCENT + TURB + "dt = 1e-9\n",
        ("solver.t_end = 0.5 s", "turbulence every 1e-09 s", "needs about"),
    ),
    "controller-ticks": (
        edit(
            POINTING,
            ('mode = "continuous"', 'mode = "discrete"\nrate = 1e6'),
            ("t_end = 0.5", "t_end = 1e6"),
        ),
        ("controller ticks at 1e+06 Hz", "needs about"),
    ),
    "wind-series-missing": (
        DESCENT + '\n[wind]\nseries = "no-such-wind.csv"\n',
        ("wind.series = 'no-such-wind.csv'", "does not exist"),
    ),
    "wind-series-suffix": (
        DESCENT + '\n[wind]\nseries = "wind.txt"\n',
        ("wind.series = 'wind.txt'", "unknown file type '.txt'"),
    ),
    "release-link-a-body": (
        edit(DESCENT, ('link = "riser"', 'link = "gondola"')),
        ("release.link = 'gondola'", "must name a tether"),
    ),
    "timeline-after-unknown": (
        edit(DEPLOY, ('after = "terminal_descent"', 'after = "terminal_descnt"')),
        ("timeline[1].after = 'terminal_descnt'", "no earlier timeline event"),
    ),
    "timeline-body-unknown": (
        edit(DEPLOY, ('body = "parachute", value = 36.0', 'body = "chute", value = 36.0')),
        ("timeline[0].conditions[0].body = 'chute'", "names no item"),
    ),
    "deploy-unstowed-tether": (
        edit(DEPLOY, ('target = "tether" }', 'target = "riser" }')),
        ("target = 'riser'", "stowed_length"),
    ),
    "names-repeated": (
        edit(DESCENT, ('name = "riser"', 'name = "tether"')),
        ("names must be unique", "'tether'"),
    ),
    "train-ends-with-a-link": (
        edit(
            DESCENT,
            ('[[train]]\ntype = "parachute"\nname = "parachute"\nmass = 1.0\nradius = 2.0\n', ""),
            ('[release]\nlink = "riser"', ""),
        ),
        ("train: has 4 items", "alternate body, link"),
    ),
    "control-without-rigid-gondola": (
        DESCENT + "\n[control]\n",
        ("control: needs a rigid_gondola",),
    ),
    "float-without-top-balloon": (
        edit(DESCENT, sub(D_ALT, '"float"')),
        ('initial.altitude = "float"', "the balloon must be the top body"),
    ),
    "terminal-lighter-than-air": (
        edit(DESCENT, ("values = [6.435e-7, 4.816]", "values = [60.0, 60.0]")),
        ("initial.velocity = 'terminal'", "lighter than air"),
    ),
    "ripstitch-f-min-above-f-max": (
        edit(PULL, ("f_min = 3000.0", "f_min = 6000.0")),
        ("f_min = 6000.0", "must be below f_max = 5000.0"),
    ),
    "ripstitch-stitch-longer-than-webbing": (
        edit(PULL, ("dx_stitch = 0.1", "dx_stitch = 3.0")),
        ("dx_stitch = 3.0", "must not exceed dx_max = 1.75"),
    ),
    "velocity-changes-unordered": (
        edit(PULL, ("{ time = 22.0", "{ time = 10.0")),
        ("train[0].velocity_changes", "strictly increasing"),
    ),
    "inflation-times-unordered": (
        edit(DESCENT, ("times = [0.0, 5.0]", "times = [5.0, 0.0]")),
        ("train[2].inflation", "strictly increasing"),
    ),
    "attitude-not-unit": (
        at(POINTING, 'altitude = "float"', "attitude = [1.0, 1.0, 0.0, 0.0]"),
        ("initial.attitude", "unit quaternion"),
    ),
    "inertia-not-positive-definite": (
        edit(POINTING, ("[0.0, 0.0, 1.0]]", "[0.0, 0.0, -1.0]]")),
        ("train[0].inertia", "not positive definite"),
    ),
    "target-above-the-horizon": (
        edit(POINTING, ("elevation_deg = -10.0", "elevation_deg = 10.0")),
        ("control.command.elevation_deg = 10.0", "below the horizon"),
    ),
    "gas-mass-with-gas-mass-inflation": (
        at(DESCENT, 'lift_gas = "helium"', "gas_mass = 1.0"),
        ('gas_mass needs inflation.kind = "radius"',),
    ),
    "float-below-the-ground": (
        edit(POINTING, ("envelope_mass = 55.50", "envelope_mass = 80.0")),
        # the point balloon's -1395 m, 11.1 m lower: the tether hangs from the bottom of
        # the 22.2-m sphere
        ("initial.altitude = 'float'", "starts down to -1406.1 m", "below ground_altitude = 0 m"),
    ),
}


@pytest.mark.parametrize("name", list(CASES))
def test_scenario_is_refused_and_changes_nothing(
    name: str, tmp_path: Path, monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    text, expected = CASES[name]
    over = list(CASES).index(name) % 2 == 1
    out = ["-o", "keep", "--overwrite"] if over else ["-o", "new/out"]
    case = Case(
        ["run", "bad.toml", *out, "--quiet", "--no-plots"],
        expected,
        {"bad.toml": text, **(KEEP if over else {})},
    )
    check_refused(case, tmp_path, monkeypatch, capsys)
