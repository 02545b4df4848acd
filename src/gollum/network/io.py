"""Save and load a GollumNetwork as one versioned ``.npz`` file.

The file holds κ, the recurrent state [C, B, I], every learnable array and a
JSON metadata record (format version, F, network config, output spec). It is
written to a temporary file and renamed, so a crash never leaves half a file;
loading validates everything before building the network, so a bad file
raises :class:`NetworkFileError` and never yields a half-loaded network.
"""

from __future__ import annotations

import json
import os
from dataclasses import asdict
from pathlib import Path
from typing import Any

import numpy as np

from gollum.atomic import read_npz, write_npz
from gollum.network.control import GollumNetwork, NetworkConfig
from gollum.network.layers import NeuronConstants
from gollum.network.output import OutputSpec
from gollum.network.parameters import NAMES, Parameters
from gollum.network.structure import Structure

FORMAT = "gollum-network"
FORMAT_VERSION = 1


class NetworkFileError(ValueError):
    """A network file is missing, corrupted or of an incompatible version."""


def network_arrays(net: GollumNetwork) -> dict[str, np.ndarray]:
    """Everything needed to rebuild ``net``, as named arrays (meta as JSON)."""
    meta = {
        "format": FORMAT,
        "version": FORMAT_VERSION,
        "n_feedback": net.n_feedback,
        "config": asdict(net.config),
        "output": net.output.to_dict(),
    }
    arrays = {f"param/{k}": v for k, v in net.params.arrays().items()}
    arrays.update(
        kappa=net.structure.kappa,
        state=net.state,
        fb_bar=net.fb_bar,
        meta=np.array(json.dumps(meta)),
    )
    return arrays


def network_from_arrays(arrays: dict[str, Any], source: str = "arrays") -> GollumNetwork:
    """Inverse of :func:`network_arrays`; raises :class:`NetworkFileError`."""
    try:
        meta = json.loads(str(arrays["meta"]))
        if meta.get("format") != FORMAT:
            raise NetworkFileError(f"{source}: not a GOLLUM network file")
        if meta.get("version") != FORMAT_VERSION:
            raise NetworkFileError(
                f"{source}: format version {meta.get('version')} is not supported "
                f"(this GOLLUM reads version {FORMAT_VERSION})"
            )
        cfg = dict(meta["config"])
        cfg["constants"] = NeuronConstants(**cfg["constants"])
        n = np.array(arrays["kappa"]).shape[0]
        stored = {
            # τ per subnetwork: files written before it walk at the config's τ
            "param/tau": np.full(n, float(cfg["tau"])),
            **{k: v for k, v in arrays.items() if k.startswith("param/")},
        }
        params = Parameters(**{k: np.array(stored[f"param/{k}"], dtype=float) for k in NAMES})
        net = GollumNetwork(
            n_feedback=int(meta["n_feedback"]),
            output=OutputSpec.from_dict(meta["output"]),
            config=NetworkConfig(**cfg),
            structure=Structure(np.array(arrays["kappa"])),
            params=params,
        )
        net.state = np.array(arrays["state"])
        if "fb_bar" in arrays:  # absent in files written before selection_smoothing
            net.fb_bar = np.array(arrays["fb_bar"], dtype=float)
    except NetworkFileError:
        raise
    except Exception as e:  # noqa: BLE001 - any inconsistency of the arrays, said once
        what = f"{type(e).__name__}: {e}"
        raise NetworkFileError(f"{source}: invalid network data ({what})") from None
    return net


def save(net: GollumNetwork, path: str | os.PathLike[str]) -> Path:
    """Write ``net`` to ``path`` atomically; return the path."""
    return write_npz(Path(path), network_arrays(net), compressed=True)


def load(path: str | os.PathLike[str]) -> GollumNetwork:
    """Read a network written by :func:`save`."""
    path = Path(path)
    if not path.is_file():
        raise NetworkFileError(f"{path}: no such network file")
    arrays = read_npz(path, NetworkFileError, "network file")
    return network_from_arrays(arrays, source=str(path))
