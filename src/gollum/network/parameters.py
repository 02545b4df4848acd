"""The learnable parameters of the network and their growth.

Every matrix is indexed by neuron along its first axis, so a subnetwork's
parameters are a block of 4 rows (and, for W_PM, 4 columns):

| name  | shape   | layer (paper Eq.)                 | initial value          |
|-------|---------|-----------------------------------|------------------------|
| W_Ip  | N × F   | I' = σ(W_Ip·FB + b_Ip)  (ip1)     | 0                      |
| b_Ip  | N       |                                   | 0                      |
| W_PM  | N × N   | PM_i = Σ_k W_PM[i,k] B_k  (pmn)   | identity (diag fixed)  |
| W_M   | N × N_a | M_j = Σ_k W_M[k,j] PM_k  (mn)     | 0 (standing)           |
| W_V   | N       | V = Σ_k W_V[k] B_k  (vn)          | 0                      |
| W_Vd  | N       | V_δ = max(ε, Σ W_Vd B)  (vcn)     | 1                      |
| W_O   | N × F   | O_i = Σ_k W_O[k,i] B_k  (on)      | 0; row k = template    |
| W_Od  | N × F   | O_δ = max(ε, Σ W_Od B)  (ocn)     | 1                      |
| tau   | N       | τ of the C/B/I rows  (ip2, tb)    | NetworkConfig.tau      |

F is the number of feedback signals (21 on MORF), N_a the number of joints.
τ is one value per subnetwork, repeated over its 4 neurons: each skill walks
at its own frequency (learned when ``LearnerConfig.tau.sigma`` > 0). Change it
only through :meth:`gollum.network.control.GollumNetwork.set_taus` (the
network rebuilds its transition matrix from it).
"""

from __future__ import annotations

from dataclasses import dataclass, fields

import numpy as np

from gollum.network.structure import NEURONS_PER_SUBNETWORK

NAMES = ("W_Ip", "b_Ip", "W_PM", "W_M", "W_V", "W_Vd", "W_O", "W_Od", "tau")


@dataclass
class Parameters:
    """Learnable weights (see the module table)."""

    W_Ip: np.ndarray
    b_Ip: np.ndarray
    W_PM: np.ndarray
    W_M: np.ndarray
    W_V: np.ndarray
    W_Vd: np.ndarray
    W_O: np.ndarray
    W_Od: np.ndarray
    tau: np.ndarray

    @classmethod
    def initial(cls, n_neurons: int, n_feedback: int, n_joints: int, tau: float) -> Parameters:
        """The paper's initial values for a network of ``n_neurons`` walking
        at propagation speed ``tau``."""
        n, f = n_neurons, n_feedback
        return cls(
            W_Ip=np.zeros((n, f)),
            b_Ip=np.zeros(n),
            W_PM=np.eye(n),
            W_M=np.zeros((n, n_joints)),
            W_V=np.zeros(n),
            W_Vd=np.ones(n),
            W_O=np.zeros((n, f)),
            W_Od=np.ones((n, f)),
            tau=np.full(n, float(tau)),
        )

    @property
    def n_neurons(self) -> int:
        """N."""
        return self.W_M.shape[0]

    def arrays(self) -> dict[str, np.ndarray]:
        """Name → array (the same objects, not copies)."""
        return {f.name: getattr(self, f.name) for f in fields(self)}

    def copy(self) -> Parameters:
        """A deep copy."""
        return Parameters(**{k: v.copy() for k, v in self.arrays().items()})

    def check_shapes(self, n_neurons: int, n_feedback: int, n_joints: int) -> None:
        """Raise ``ValueError`` naming the first array whose shape is wrong
        (or τ outside (0, 1), or not one value per subnetwork)."""
        expected = Parameters.initial(n_neurons, n_feedback, n_joints, 0.5).arrays()
        for name, value in self.arrays().items():
            if value.shape != expected[name].shape:
                raise ValueError(
                    f"parameter {name} has shape {value.shape}, expected {expected[name].shape}"
                )
            if not np.isfinite(value).all():
                raise ValueError(f"parameter {name} contains NaN or Inf")
        per_subnetwork = self.tau.reshape(-1, NEURONS_PER_SUBNETWORK)
        if np.any(self.tau <= 0) or np.any(self.tau >= 1) or np.ptp(per_subnetwork, axis=1).any():
            raise ValueError("parameter tau must be in (0, 1), one value per subnetwork")

    def grow(self, source: int) -> Parameters:
        """Parameters with one more subnetwork, a copy of ``source``.

        Direct knowledge transfer (paper §Neurogenesis): the new block of
        rows of W_Ip, b_Ip, W_M, W_V, W_Vd, W_O, W_Od equals the source's.
        In W_PM the new block is the identity (its own patterns); the new
        subnetwork's supplementary links to third subnetworks copy the
        source's, in both directions; links between source and new are 0.
        """
        n = self.n_neurons
        p = NEURONS_PER_SUBNETWORK
        src = slice(p * source, p * (source + 1))
        new = slice(n, n + p)
        out = {}
        for name, value in self.arrays().items():
            if name == "W_PM":
                continue
            out[name] = np.concatenate([value, value[src]], axis=0)
        w_pm = np.zeros((n + p, n + p))
        w_pm[:n, :n] = self.W_PM
        w_pm[new, :n] = self.W_PM[src, :]
        w_pm[:n, new] = self.W_PM[:, src]
        w_pm[new, src] = 0.0
        w_pm[src, new] = 0.0
        w_pm[new, new] = np.eye(p)
        out["W_PM"] = w_pm
        return Parameters(**out)
