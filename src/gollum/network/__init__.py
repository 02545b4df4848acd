"""The interpretable neural control network (paper §Interpretable Neural Control)."""

from gollum.network.classifier import fit_selection
from gollum.network.control import SIGNALS, GollumNetwork, NetworkConfig
from gollum.network.io import NetworkFileError, load, save
from gollum.network.layers import NeuronConstants
from gollum.network.output import OutputSpec
from gollum.network.parameters import Parameters
from gollum.network.policy import Policy
from gollum.network.structure import NEURONS_PER_SUBNETWORK, Structure

__all__ = [
    "NEURONS_PER_SUBNETWORK",
    "SIGNALS",
    "GollumNetwork",
    "NetworkConfig",
    "NetworkFileError",
    "NeuronConstants",
    "OutputSpec",
    "Parameters",
    "Policy",
    "Structure",
    "fit_selection",
    "load",
    "save",
]
