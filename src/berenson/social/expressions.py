"""The robot's internal state IS and the names of facial expressions.

IS has one neuron per emotional value, in the brain's value order (positive, negative,
neutral, surprise), so a recognised expression can be fed to the value conditioning (Cond.2)
as it is. Face folders may name expressions the Yale way (happy, sad, surprised, normal), by
value, or by the head's expression names (joy, sadness).
"""

from __future__ import annotations

import numpy as np

from berenson.brain.brain import EMOTIONAL_VALUES

#: IS neurons, in the brain's value order.
VALUES: tuple[str, ...] = EMOTIONAL_VALUES

#: Accepted names of an expression -> value.
NAMES: dict[str, str] = {
    "happy": "positive",
    "sad": "negative",
    "surprised": "surprise",
    "normal": "neutral",
    "positive": "positive",
    "negative": "negative",
    "surprise": "surprise",
    "neutral": "neutral",
    "joy": "positive",
    "sadness": "negative",
}

#: Yale conditions that are not one of the four expressions: skipped when reading a folder.
YALE_OTHER = frozenset(
    {"sleepy", "wink", "glasses", "noglasses", "centerlight", "leftlight", "rightlight"}
)


def value_of(name: str) -> str | None:
    """The value an expression name stands for (case-insensitive), None if unknown."""
    return NAMES.get(name.strip().lower())


def one_hot(value: str) -> np.ndarray:
    """IS as a one-hot vector for ``value``."""
    v = np.zeros(len(VALUES))
    v[VALUES.index(value)] = 1.0
    return v
