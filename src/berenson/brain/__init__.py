"""What, where and appreciation: the brain that learns and answers images."""

from berenson.brain.brain import EMOTIONAL_VALUES, Answer, Brain, BrainParams
from berenson.brain.where import WhereParams

__all__ = ["EMOTIONAL_VALUES", "Answer", "Brain", "BrainParams", "WhereParams"]
