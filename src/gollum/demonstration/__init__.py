"""Programming by demonstration (paper §Discussion): GOLLUM's network fitted
to demonstrated joint motion, one subnetwork per distinct action sequence
(docs/demonstration.md)."""

from gollum.demonstration.demonstration import (
    Demonstration,
    DemonstrationFileError,
    load,
    save,
)
from gollum.demonstration.fit import Imitation, ImitationConfig, imitate
from gollum.demonstration.motions import MOTIONS, Cycle, Motion
from gollum.demonstration.record import record

__all__ = [
    "MOTIONS",
    "Cycle",
    "Demonstration",
    "DemonstrationFileError",
    "Imitation",
    "ImitationConfig",
    "Motion",
    "imitate",
    "load",
    "record",
    "save",
]
