"""Unilateral viscoelastic tether segment (paper Sec. II.B, after Eq. 3; docs/model.md)."""

import math

from flighttrain.physics.jit import jit


@jit
def tension_raw(length: float, length_rate: float, l0: float, ea: float, damping: float) -> float:
    """Signed axial force K eps + C eps_dot [N], before the unilateral clip (paper after Eq. 3).

    length, l0 [m]; length_rate [m/s]; ea = K = EA [N]; damping = C [N s] (per unit strain
    rate). Negative means the segment would push: see `tension`.
    """
    return ea * (length - l0) / l0 + damping * length_rate / l0


@jit
def tension(length: float, length_rate: float, l0: float, ea: float, damping: float) -> float:
    """Tether tension |T| = max(0, K eps + C eps_dot) for eps > 0, else 0 [N].

    Unilateral (paper after Eq. 3): a slack tether pushes nothing, and a tether shorter
    than l0 pulls nothing either, however fast it is extending: its fibres are not yet
    straight, so its damper carries no load (the same rule as MoorDyn's segments).
    """
    if length <= l0:
        return 0.0
    t = tension_raw(length, length_rate, l0, ea, damping)
    return t if t > 0.0 else 0.0


def damping_from_ratio(ratio: float, ea: float, l0: float, node_mass: float) -> float:
    """Strain-rate damping C [N s] from a damping ratio zeta (docs/model.md).

    A segment is a spring k = EA/l0 [N/m] on a node of mass m [kg]; a dashpot c = 2 zeta
    sqrt(k m) [N s/m] gives that damping ratio, and C = c l0 because the force is
    C eps_dot = C ldot / l0.
    """
    k = ea / l0
    return 2.0 * ratio * math.sqrt(k * node_mass) * l0
