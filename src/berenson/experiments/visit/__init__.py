"""A visit of the museum: teaching, the robot's walk, its metrics, the simulated observers and
the reports.

Modules
-------
``run`` (the teaching and visiting phases, metrics: ``run_visit``), ``parallel`` (visits on
local processes or Dask), ``observers`` (simulated visitors who mark what the robot seems to
like: the seeds' Table V), ``readability`` (Table V over several visits), ``report``
(HTML/PNG/JSON/CSV), ``tables`` and ``text`` (the map with its legend; tables and printed
lines in words).
"""

from berenson.experiments.visit.run import (
    AIMS_IN_WORDS,
    LABELS,
    SEED_COLUMNS,
    VisitParams,
    VisitResult,
    meets_every_aim,
    rooms_reached,
    run_visit,
    summarise_visits,
    teach,
    teaching_judgements,
    wilson_interval,
)

__all__ = [
    "AIMS_IN_WORDS",
    "LABELS",
    "SEED_COLUMNS",
    "VisitParams",
    "VisitResult",
    "meets_every_aim",
    "rooms_reached",
    "run_visit",
    "summarise_visits",
    "teach",
    "teaching_judgements",
    "wilson_interval",
]
