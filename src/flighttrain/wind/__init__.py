"""Wind: seeded Gauss-Markov turbulence series, their files, and fitting them to a
measured record (paper Sec. IV, docs/model.md; docs/wind.md)."""
