"""Pure force laws. Every function is compiled with Numba and callable from Python.

SI units throughout; each function names its source. Nothing here knows about state
vectors, scenarios or integrators.
"""
