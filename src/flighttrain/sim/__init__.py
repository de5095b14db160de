"""Integration: the integrator wrapper, events, and the driver that composes them."""
