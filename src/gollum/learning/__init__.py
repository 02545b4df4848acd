"""Dual learning, critics, neurogenesis and the online loop (paper §Dual Layer
Learning, §Subnetwork Neurogenesis)."""

from gollum.learning.config import LearnerConfig
from gollum.learning.evaluate import Evaluation, Evaluations, frozen
from gollum.learning.learner import GollumLearner
from gollum.learning.loop import Run, advance, learn, reopen, resume, start
from gollum.learning.run_config import RunConfig

__all__ = [
    "Evaluation",
    "Evaluations",
    "GollumLearner",
    "LearnerConfig",
    "Run",
    "RunConfig",
    "advance",
    "frozen",
    "learn",
    "reopen",
    "resume",
    "start",
]
