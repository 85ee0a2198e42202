"""rodchain as a cosseratbench solver: the suite's quasi-static experiments solved as
equilibria by `rodchain solve` (the repository's JSON case format)."""

__version__ = "0.1.0"
