"""Neural groups of the PerAc architecture, each a small testable piece.

- :mod:`~berenson.neural.saw`: selective adaptive winner (online k-means with vigilance)
- :mod:`~berenson.neural.wta`: winner-take-all
- :mod:`~berenson.neural.lms`: least-mean-square (Widrow-Hoff) conditioning
- :mod:`~berenson.neural.population_code`: Gaussian population coding and circular shifts
- :mod:`~berenson.neural.field`: Amari dynamic neural field (motor control)
"""
