"""GollumNetwork: the interpretable neural control (paper §Interpretable Neural Control).

One call of :meth:`GollumNetwork.step` advances the seven layers in order:

    FB  →  I' = σ(W_Ip FB + b_Ip)                                   (Eq. ip1)
           S = the winning subnetwork's neurons (winner-take-all on I')
           I[t+1] = ReLU(w_IC C + τ S + (1 − τ) I − 1)               (Eq. ip2)
           C[t+1] = σ(w_CC C + w_CB B + w_CI I + b)                  (Eq. zpg)
           B[t+1] = min(1, ReLU(w_BC C + (1 − τ) B))                 (Eq. tb)
           PM = W_PM B / ΣB                                           (Eq. pmn)
           M = tanh(g ⊙ (W_Mᵀ PM / ΣPM)),  q = clip(q₀ + M, q_lo, q_hi)  (Eq. mn)

and, read on demand from B, the critics V = W_V·B/ΣB, V_δ = max(ε, W_Vd·B/ΣB),
O = W_Oᵀ B/ΣB, O_δ = max(ε, W_Odᵀ B/ΣB) (Eqs. vn, vcn, on, ocn). The ΣB and
ΣPM normalisations and the tanh are the authors' code (the authors' GOLLUM code).
Every signal is readable by name through :attr:`GollumNetwork.signals`.

S is this project's reading of "only the classification signals that
correspond to the active behaviors ... activate, resulting in one hidden
state ... at a time" (paper): the subnetwork whose neurons score highest in
I' on average is selected, S_i = 1 for its neurons and 0 elsewhere, so at
every branch exactly one successor is triggered (a soft I' can select none
and stall the ring, or two and run two rings at once; docs/network.md).
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass, field, replace
from typing import Any

import numpy as np

from gollum.network import gradients
from gollum.network.compiled import csr as compiled_csr
from gollum.network.compiled import kernel as compiled_kernel
from gollum.network.compiled import requested as compiled_requested
from gollum.network.layers import (
    ACTIVE,
    DENSE_LIMIT,
    SPARSE_SHARE,
    TINY,
    BasisInhibition,
    NeuronConstants,
    retimed,
    sigmoid,
    transition_parts,
)
from gollum.network.output import OutputSpec
from gollum.network.parameters import Parameters
from gollum.network.structure import NEURONS_PER_SUBNETWORK, Structure

SIGNALS = ("FB", "I_prime", "I", "C", "B", "PM", "M", "V", "V_delta", "O", "O_delta")
"""Names of the probeable signals, in layer order."""


def winner(ip: np.ndarray, n_subnetworks: int) -> int:
    """The selected subnetwork: the highest mean I' score over its neurons."""
    if n_subnetworks == 1:
        return 0
    return int(np.argmax(ip.reshape(n_subnetworks, -1).mean(axis=1)))


MAX_STEPS = 10_000
"""The most steps of the warm-up and of the selection's low-pass (500 s at 20 Hz)."""


@dataclass(frozen=True)
class NetworkConfig:
    """Fixed hyper-parameters of the network.

    Attributes:
        tau: τ, propagation speed of the C/B/I layers; sets the walking
            frequency (authors' code: 0.18). The initial τ of every
            subnetwork: each then keeps its own (``Parameters.tau``).
        basis_inhibition: off-diagonal w_BC shaping, ``"code"`` (default:
            chosen by measurement, see docs/network.md) or ``"paper"``
            (see :func:`gollum.network.layers.w_bc`).
        warmup_steps: steps run by :meth:`GollumNetwork.reset` before waiting
            for a subnetwork's first neuron to lead (authors' code: 20).
        constants: the C-layer constants and the bound floor ε.
        selection_smoothing: T, steps of an exponential low-pass on the FB
            that I' sees, FB̄ ← FB̄ + (FB − FB̄)/T (0: the paper's Eq. ip1 on
            the instantaneous FB). About one gait cycle removes the pitch
            swing of the gait from the skill selection (docs/network.md).
        links: how a grown ring is linked into κ: ``all`` (default: with
            every ring, so every skill is one transition from every other)
            or ``tree`` (the paper: only with the ring it grew from, the
            previously active one; :meth:`Structure.grow`).
    """

    tau: float = 0.18
    basis_inhibition: BasisInhibition = "code"
    warmup_steps: int = 20
    constants: NeuronConstants = field(default_factory=NeuronConstants)
    selection_smoothing: float = 0.0
    links: str = "all"

    def __post_init__(self) -> None:
        for name in ("tau", "warmup_steps", "selection_smoothing"):
            value = getattr(self, name)
            if isinstance(value, bool) or not isinstance(value, int | float):
                raise ValueError(f"NetworkConfig.{name} must be a number, got {value!r}")
        if not 0.0 < self.tau < 1.0:
            raise ValueError(f"NetworkConfig.tau must be in (0, 1), got {self.tau}")
        if self.basis_inhibition not in ("paper", "code"):
            raise ValueError(
                "NetworkConfig.basis_inhibition must be 'paper' or 'code', "
                f"got {self.basis_inhibition!r}"
            )
        if self.links not in ("all", "tree"):
            raise ValueError(f"NetworkConfig.links must be 'all' or 'tree', got {self.links!r}")
        if not (isinstance(self.warmup_steps, int) and 0 <= self.warmup_steps <= MAX_STEPS):
            raise ValueError(
                f"NetworkConfig.warmup_steps must be a whole number in [0, {MAX_STEPS}], "
                f"got {self.warmup_steps}"
            )
        if not (self.selection_smoothing == 0 or 1 <= self.selection_smoothing <= MAX_STEPS):
            raise ValueError(
                f"NetworkConfig.selection_smoothing must be 0 (off) or in [1, {MAX_STEPS}] steps, "
                f"got {self.selection_smoothing}"
            )


class GollumNetwork:
    """The growable interpretable controller.

    Args:
        n_feedback: F, length of the observation vector FB.
        output: the robot's joints, gains, standing offsets and limits.
        config: fixed hyper-parameters.
        structure: κ; one ring if omitted.
        params: learnable weights; the paper's initial values if omitted.
        compiled: step in compiled code (:mod:`gollum.network.compiled`,
            the same equations, equal to rounding); default: what
            ``GOLLUM_COMPILED`` asks for (the NumPy step when unset).
    """

    def __init__(
        self,
        n_feedback: int,
        output: OutputSpec,
        config: NetworkConfig | None = None,
        structure: Structure | None = None,
        params: Parameters | None = None,
        compiled: bool | None = None,
    ) -> None:
        if n_feedback < 1:
            raise ValueError(f"n_feedback must be >= 1, got {n_feedback}")
        self.n_feedback = n_feedback
        self.output = output
        self.config = config or NetworkConfig()
        self.structure = structure or Structure.single()
        n = self.structure.n_neurons
        self.params = params or Parameters.initial(n, n_feedback, output.n_joints, self.config.tau)
        self.params.check_shapes(n, n_feedback, output.n_joints)
        use = compiled_requested() if compiled is None else compiled
        self._kernel = compiled_kernel() if use else None
        self._x = self._blank_state(n)
        self.fb_bar = np.zeros(n_feedback)
        """FB̄, the low-passed feedback I' sees (NetworkConfig.selection_smoothing)."""
        self._selected = 0
        self.deadlocks = 0
        """How many times :meth:`step` has found the C layer deadlocked and
        restarted it (:meth:`_deadlocked`)."""
        self._derive()
        self._clear_outputs()

    # ----------------------------------------------------------------- structure
    @property
    def compiled(self) -> bool:
        """Whether :meth:`step` runs in compiled code (:mod:`gollum.network.compiled`)."""
        return self._kernel is not None

    @property
    def n_neurons(self) -> int:
        """N = 4K."""
        return self.structure.n_neurons

    @property
    def n_subnetworks(self) -> int:
        """K."""
        return self.structure.n_subnetworks

    @property
    def taus(self) -> np.ndarray:
        """τ of each subnetwork (K, a copy): each skill's propagation speed."""
        return self.params.tau[::NEURONS_PER_SUBNETWORK].copy()

    def set_taus(self, taus: np.ndarray) -> None:
        """Set each subnetwork's τ (K values in (0, 1)), hence its walking
        frequency, without touching the weights."""
        taus = np.asarray(taus, dtype=float)
        if taus.shape != (self.n_subnetworks,) or np.any(taus <= 0) or np.any(taus >= 1):
            raise ValueError(f"taus must be {self.n_subnetworks} values in (0, 1), got {taus}")
        self.params.tau[:] = np.repeat(taus, NEURONS_PER_SUBNETWORK)
        self._retime()

    def _derive(self) -> None:
        """Rebuild the κ-derived fixed weights (after growth)."""
        c = self.config
        self._parts = transition_parts(self.structure, c.constants, c.basis_inhibition)
        self._restart = c.constants.restart
        self._smoothing = 1.0 / c.selection_smoothing if c.selection_smoothing else 0.0
        self._n, self._k = self.n_neurons, self.n_subnetworks
        self._onehot = np.repeat(np.eye(self._k), NEURONS_PER_SUBNETWORK, axis=1)
        o = self.output
        # tanh keeps M in (−1, 1): clip only joints whose limits are tighter
        self._clip = bool(np.any(o.offsets - 1 < o.lower) or np.any(o.offsets + 1 > o.upper))
        self._joints = np.stack([o.gains, o.offsets, o.lower, o.upper])
        self._retime()

    def _retime(self) -> None:
        """The τ-dependent part: A = F + diag(τ_rows) T, and τ S of Eq. (ip2)."""
        self._a = retimed(self._parts, self.params.tau)
        self._tau_s = self._onehot * self.params.tau
        if self._kernel is not None:
            self._csr = compiled_csr(self._a)

    def retime(self, tau: float) -> None:
        """Every subnetwork at propagation speed ``tau`` (its default for new
        ones too), without touching the weights."""
        self.config = replace(self.config, tau=tau)
        self.set_taus(np.full(self.n_subnetworks, tau))

    def grow(self, source: int, parent: int | None = None) -> int:
        """Add a subnetwork copied from ``source``; return its index. With
        ``NetworkConfig.links = "tree"`` it is linked only with ring
        ``parent`` (default: ``source``).

        The ring state of the existing neurons is kept; the new ones start at 0.
        """
        self.structure.neurons(source)  # a clear error for an unknown source
        tree = self.config.links == "tree"
        link = (source if parent is None else parent) if tree else None
        self.structure = self.structure.grow(link)
        self.params = self.params.grow(source)
        c, b, i = np.split(self._x[:-1], 3)
        pad = np.zeros(self.n_neurons - c.size)
        self._x = np.concatenate([c, pad, b, pad, i, pad, [1.0]])
        self._derive()
        self._clear_outputs()
        return self.n_subnetworks - 1

    # --------------------------------------------------------------------- state
    @staticmethod
    def _blank_state(n: int) -> np.ndarray:
        """[C, B, I, 1] at rest; the trailing 1 carries the biases of A."""
        x = np.zeros(3 * n + 1)
        x[-1] = 1.0
        return x

    @property
    def state(self) -> np.ndarray:
        """The recurrent state [C, B, I] (a copy)."""
        return self._x[:-1].copy()

    @state.setter
    def state(self, x: np.ndarray) -> None:
        x = np.asarray(x, dtype=float)
        if x.shape != (3 * self.n_neurons,) or not np.isfinite(x).all():
            raise ValueError(f"state must be finite with shape ({3 * self.n_neurons},)")
        self._x = np.append(x, 1.0)
        self._clear_outputs()

    def _clear_outputs(self) -> None:
        n = self.n_neurons
        self._fb = np.zeros(self.n_feedback)
        self._ip: np.ndarray | None = np.zeros(n)
        self._raw = np.zeros(n)
        self._m = np.zeros(self.output.n_joints)
        self._q = self.output.offsets.copy()

    def reset(self, fb: np.ndarray | None = None) -> np.ndarray:
        """Clear the state and warm the rings up (the authors' GOLLUM code).

        Runs ``warmup_steps`` steps, then on until the strongest basis is a
        subnetwork's first neuron, so every episode starts at a stance onset.
        Returns the joint targets of the last warm-up step.
        """
        fb = np.zeros(self.n_feedback) if fb is None else self._check_feedback(fb)
        self._x = self._blank_state(self.n_neurons)
        self._clear_outputs()
        self.fb_bar = np.array(fb, dtype=float)
        firsts = set(self.structure.first_neurons().tolist())
        for _ in range(self.config.warmup_steps):
            self.step(fb)
        for _ in range(50 * 4 * int(1 + 1 / self.params.tau.min())):
            if int(np.argmax(self.B)) in firsts:
                break
            self.step(fb)
        return self._q.copy()

    # ---------------------------------------------------------------------- step
    def _check_feedback(self, fb: np.ndarray) -> np.ndarray:
        fb = np.asarray(fb, dtype=float)
        if fb.shape != (self.n_feedback,):
            raise ValueError(f"feedback must have length {self.n_feedback}, got shape {fb.shape}")
        # one reduction on the hot path; the element test only if it is not finite
        if not math.isfinite(np.add.reduce(fb)) and not np.isfinite(fb).all():
            bad = np.flatnonzero(~np.isfinite(fb)).tolist()
            raise ValueError(f"feedback contains NaN or Inf at indices {bad}")
        return fb

    def step(self, fb: np.ndarray) -> np.ndarray:
        """Advance one control step with feedback ``fb``; return joint targets
        q (a new array each step)."""
        fb = self._check_feedback(fb)
        if self._kernel is not None:
            return self._compiled_step(self._kernel, fb)
        n, x = self._n, self._x
        if self._smoothing:  # FB̄ ← FB̄ + (FB − FB̄)/T, the input of I'
            self.fb_bar += (fb - self.fb_bar) * self._smoothing
        if self._k > 1:
            self._ip = self._selection(fb)
            k = winner(self._ip, self._k)
        else:  # one skill is always selected; I' is computed only if read (signals)
            self._ip, k = None, 0
        self._selected = k
        pre = self._a @ x
        sigmoid(pre[:n], out=x[:n])
        np.minimum(np.maximum(pre[n : 2 * n], 0.0), 1.0, out=x[n : 2 * n])
        np.maximum(pre[2 * n :] + self._tau_s[k], 0.0, out=x[2 * n : 3 * n])
        c = x[:n]
        top = np.maximum.reduce(c)
        if top < self._restart:
            x[0] = 1.0
        elif np.add.reduce(c) - top > 0.5 and self._deadlocked():
            self._unlock(k)
        self._fb = fb
        self._motor()
        return self._q

    def _compiled_step(self, kernel: Callable[..., Any], fb: np.ndarray) -> np.ndarray:
        """:meth:`step` in one compiled call (:func:`gollum.network.compiled.step`)."""
        p = self.params
        k, check, raw, m, q, ip = kernel(
            *self._csr, self._x, p.tau, fb, self.fb_bar, self._smoothing, p.W_Ip, p.b_Ip,
            p.W_PM, p.W_M, self._joints, self._clip, self._restart, self._n > DENSE_LIMIT,
        )  # fmt: skip
        self._ip, self._selected = (ip if self._k > 1 else None), k
        if check and self._deadlocked():
            self._unlock(k)
        self._fb, self._raw, self._m = fb, raw, m
        if not math.isfinite(np.add.reduce(m)):
            self._not_finite()
        self._q = q
        return q

    def _deadlocked(self) -> bool:
        """Whether the C layer holds a state no transition leads out of:
        more than two C neurons above ½, or two that κ does not link.

        A healthy ring hands over from one neuron to its successor, so at
        most two neurons, linked in κ, are on at once. With rings at
        different τ a selection that flickers between skills in a hand-over
        can leave neurons of several rings held on by their self-excitation,
        each inhibiting the others' successors: the ring never advances
        again (docs/network.md, the C-layer deadlock).
        """
        on = np.flatnonzero(self.C > 0.5)
        if on.size != 2:
            return bool(on.size > 2)
        a, b = on
        kappa = self.structure.kappa
        return not (kappa[a, b] or kappa[b, a])

    def _unlock(self, k: int) -> None:
        """Restart a deadlocked C layer at the selected skill ``k``'s first
        neuron (its stance onset), as the restart rule of Eq. (zpg) restarts
        a silent one; counted in :attr:`deadlocks`."""
        n = self._n
        self._x[:n] = 0.0
        self._x[2 * n : 3 * n] = 0.0
        self._x[NEURONS_PER_SUBNETWORK * k] = 1.0
        self.deadlocks += 1

    def _selection(self, fb: np.ndarray) -> np.ndarray:
        """I' = σ(W_Ip FB + b_Ip) (Eq. ip1), on FB̄ when smoothed."""
        p = self.params
        return sigmoid(p.W_Ip @ (self.fb_bar if self._smoothing else fb) + p.b_Ip)

    def _motor(self) -> None:
        """M and q from the current bases (Eqs. pmn, mn).

        With raw = W_PM B, PM = raw / ΣB and ΣPM = Σraw / ΣB, so
        u = W_Mᵀ PM / ΣPM = W_Mᵀ raw / Σraw: ΣB cancels on the hot path.
        """
        n = self._n
        b = self._x[n : 2 * n]
        active = np.flatnonzero(b > ACTIVE) if n > DENSE_LIMIT else None
        if active is not None and active.size * SPARSE_SHARE < n:
            self._raw = raw = self.params.W_PM[:, active] @ b[active]  # few active columns
        else:
            self._raw = raw = self.params.W_PM @ b
        s = np.add.reduce(raw)
        o = self.output
        self._m = np.tanh((raw @ self.params.W_M) * (o.gains / (s if abs(s) > TINY else TINY)))
        q = o.offsets + self._m
        if not math.isfinite(np.add.reduce(q)):
            self._not_finite()
        self._q = np.minimum(np.maximum(q, o.lower), o.upper) if self._clip else q

    def _not_finite(self) -> None:
        """Raise the error of a step whose joint targets are not finite."""
        bad = [k for k, v in self.params.arrays().items() if not np.isfinite(v).all()]
        raise ValueError(
            "joint targets are not finite: "
            + (f"parameter(s) {', '.join(bad)} hold NaN or Inf" if bad else "overflow")
        )

    # ------------------------------------------------------------------ signals
    @property
    def C(self) -> np.ndarray:
        """Sequential central pattern (discrete internal state)."""
        return self._x[: self.n_neurons]

    @property
    def B(self) -> np.ndarray:
        """Triangular bases (smooth internal state)."""
        n = self.n_neurons
        return self._x[n : 2 * n]

    @property
    def I(self) -> np.ndarray:  # noqa: E743 - the paper's symbol
        """Selection signals."""
        return self._x[2 * self.n_neurons : 3 * self.n_neurons]

    def _normalised_bases(self) -> np.ndarray:
        b = self.B
        return b / max(b.sum(), TINY)

    def critics(self) -> dict[str, np.ndarray]:
        """V, V_δ, O, O_δ for the current bases (Eqs. vn, vcn, on, ocn)."""
        bn, p, eps = self._normalised_bases(), self.params, self.config.constants.epsilon
        return {
            "V": np.asarray(p.W_V @ bn),
            "V_delta": np.asarray(max(eps, float(p.W_Vd @ bn))),
            "O": bn @ p.W_O,
            "O_delta": np.maximum(eps, bn @ p.W_Od),
        }

    @property
    def signals(self) -> dict[str, np.ndarray]:
        """Every layer's signal after the last step, by name (copies)."""
        out: dict[str, Any] = {
            "FB": self._fb,
            "I_prime": self._selection(self._fb) if self._ip is None else self._ip,
            "I": self.I,
            "C": self.C,
            "B": self.B,
            "PM": self._raw / max(self.B.sum(), TINY),
            "M": self._m,
        }
        out.update(self.critics())
        return {k: np.array(v, dtype=float) for k, v in out.items()}

    @property
    def selected(self) -> int:
        """The subnetwork S selected at the last step."""
        return self._selected

    @property
    def joint_targets(self) -> np.ndarray:
        """q of the last step."""
        return self._q.copy()

    # ---------------------------------------------------------------- gradients
    def motor_gradient(self) -> tuple[np.ndarray, np.ndarray]:
        """|∂M_j/∂W_M[k, j]| = ``rows[k] * cols[j]`` at the last step
        (:func:`gollum.network.gradients.motor_gradient`)."""
        rows, cols = gradients.motor_gradient(self._raw[None], self._m[None], self.output.gains)
        return rows[0], cols[0]

    def premotor_gradient(self) -> tuple[np.ndarray, np.ndarray]:
        """Σ_j |∂M_j/∂W_PM[i, k]| = ``rows[i] * cols[k]`` at the last step
        (:func:`gollum.network.gradients.premotor_gradient`)."""
        rows, cols = gradients.premotor_gradient(
            self._raw[None], self._m[None], self.B[None], self.params.W_M, self.output.gains
        )
        return rows[0], cols[0]

    def trace(self) -> tuple[np.ndarray, np.ndarray, np.ndarray, int]:
        """What a learner keeps of the last step: B (a copy), raw = W_PM B
        and M (new arrays each step, not copied), and the leading C neuron."""
        n = self._n
        return self._x[n : 2 * n].copy(), self._raw, self._m, int(np.argmax(self._x[:n]))

    @property
    def signals_M(self) -> np.ndarray:
        """M of the last step (a copy), without building the other signals."""
        return self._m.copy()

    @property
    def premotor_raw(self) -> np.ndarray:
        """raw = W_PM B of the last step (what the gradients are built from)."""
        return self._raw.copy()
