"""GOLLUM fitted to a demonstration (paper §Discussion: programming by
demonstration "by only replacing the locomotion reward ... and value
prediction (neurogenesis) with a fitting error function (supervised
learning). The core neural control structure remains unchanged.").

The network is the locomotion network; only what learns differs:

1. **Timing.** The demonstration's period (autocorrelation, refined on the
   difference between q(t) and q(t + m P) within one part); τ matched to it
   on a network of two rings (their branches change the period), in the
   middle of the τ range where the ring locks to that period
   (:func:`match_tau`); the ring's phase (the lead: steps run before the
   first sample) chosen so that its cycles each fit the demonstration best,
   among those starting a cycle near the first change of context
   (:func:`align`).
2. **Primary learning, supervised.** Given the bases, the motor layer is
   linear in W_M before its tanh (Eq. mn: M = tanh(g ⊙ W_Mᵀ PM/ΣPM)), so
   W_M is the ridge least-squares fit of u = artanh(q* − q₀)/g on the
   normalised premotor signals PM/ΣPM, pulled towards the weights it had
   (the copied skill's after a growth). W_PM stays the identity: its in-ring
   block only reweights the same four bases, so it adds nothing a fit of
   W_M cannot do (docs/demonstration.md).
3. **Neurogenesis on fitting error.** The demonstration is read one ring
   cycle (a window) at a time. Each skill's value V (W_V) predicts the
   fitting error it makes (the mean worst-joint RMS error of the windows it
   owns) and V_δ (W_Vd) bounds it (max(tolerance, 3 sd)); its templates O,
   O_δ (W_O, W_Od) hold the context it was taught under. A skill holds a
   window when its error on it is within V + V_δ and the window's context
   within O ± O_δ. The best holder is reused; after ``patience`` windows in
   a row that no skill holds, a new subnetwork grows, copied from the skill
   that fits best (direct transfer), and is fitted to them. The selection
   I' is trained on the templates (:func:`gollum.network.fit_selection`),
   and each change of context reaches the network a quarter period before
   the ring's switching cycle (:func:`cues`), so the context input switches
   skills on time at replay.
4. **Replay.** The fitted network drives the robot; the error between the
   demonstrated and the replayed joint angles (advanced by the servo lag) is
   added to the commanded targets and W_M refitted (iterative learning
   control, the replay loop of the paper's primary learning) until every
   segment is within the tolerance.
"""

from __future__ import annotations

import time
from collections.abc import Callable
from dataclasses import dataclass, field, replace

import numpy as np

from gollum.demonstration.demonstration import Demonstration
from gollum.demonstration.period import demo_period, match_tau
from gollum.network import GollumNetwork, NetworkConfig, OutputSpec, fit_selection
from gollum.network.structure import NEURONS_PER_SUBNETWORK
from gollum.network.timing import ring_run

_EDGE = 0.999
"""|q* − q₀| is kept below this before artanh (tanh's range is open)."""


@dataclass(frozen=True)
class ImitationConfig:
    """Settings of :func:`imitate`.

    Attributes:
        tolerance: ε of the fitting error (rad): the floor of V_δ and the
            replay error every segment must reach.
        spread: V_δ and O_δ are this many standard deviations of a skill's
            window errors and contexts (or the floors).
        context_band: the floor of O_δ.
        ridge: λ of the least-squares fit of W_M.
        iterations: most replay refinements.
        gain: the share of the replay error added to the targets per refinement.
        patience: windows in a row that no skill holds before one grows
            (as the locomotion learner's growth.patience).
        cue_lead: how early the network is given the context, as a share of
            the period (:func:`cues`; 0: at the switching cycle start).
    """

    tolerance: float = 0.05
    spread: float = 3.0
    context_band: float = 0.25
    ridge: float = 1e-4
    iterations: int = 20
    gain: float = 1.0
    patience: int = 2
    cue_lead: float = 0.25

    def __post_init__(self) -> None:
        for name in ("tolerance", "spread", "context_band", "gain"):
            if not getattr(self, name) > 0:
                raise ValueError(f"ImitationConfig.{name} must be positive")
        if self.ridge < 0 or self.iterations < 0:
            raise ValueError("ImitationConfig.ridge and iterations must be >= 0")
        if self.patience < 1:
            raise ValueError("ImitationConfig.patience must be >= 1")
        if not 0.0 <= self.cue_lead < 1.0:
            raise ValueError("ImitationConfig.cue_lead must be in [0, 1)")


@dataclass
class Imitation:
    """A fitted network and how it got there."""

    network: GollumNetwork
    tau: float
    period_steps: float
    lead: int
    windows: list[tuple[int, int, int]]
    """(start, stop, skill) of each demonstration cycle in the growth pass."""
    context: np.ndarray
    """The feedback the network reads at each demonstration sample."""
    context_names: tuple[str, ...]
    selected: np.ndarray = field(default_factory=lambda: np.zeros(0, dtype=int))
    """The skill the I layer selected at each sample of the last replay."""
    q_replay: np.ndarray = field(default_factory=lambda: np.zeros((0, 0)))
    segments: list[dict] = field(default_factory=list)
    history: list[float] = field(default_factory=list)
    """The worst segment RMS error after each replay (rad)."""
    fit_seconds: float = 0.0
    """Wall time of timing, growth and the first fit (before any replay)."""


# ------------------------------------------------------------------ motor fit
def motor_targets(q: np.ndarray, spec: OutputSpec) -> np.ndarray:
    """u with q₀ + tanh(g u) = q (Eq. mn inverted), q kept inside tanh's range."""
    m = np.clip(np.asarray(q) - spec.offsets, -_EDGE, _EDGE)
    return np.arctanh(m) / spec.gains


def motor_output(r: np.ndarray, w_m: np.ndarray, spec: OutputSpec) -> np.ndarray:
    """q = q₀ + tanh(g ⊙ R W_M) for normalised premotor rows R (Eq. mn)."""
    return spec.offsets + np.tanh((r @ w_m) * spec.gains)


def fit_motor(r: np.ndarray, u: np.ndarray, prior: np.ndarray, ridge: float) -> np.ndarray:
    """argmin ‖R W − U‖² + λ ‖W − W_prior‖² (ridge towards the prior)."""
    a = r.T @ r + ridge * np.eye(r.shape[1])
    return np.linalg.solve(a, r.T @ u + ridge * prior)


def worst_joint_rms(error: np.ndarray) -> float:
    """The largest per-joint RMS of an error block (T × J)."""
    return float(np.sqrt(np.mean(np.square(error), axis=0)).max())


# ------------------------------------------------------------------ growth
def _set_critics(net: GollumNetwork, k: int, errors: list[float], ctx: np.ndarray, cfg) -> None:  # noqa: ANN001
    """V, V_δ (fitting error) and O, O_δ (context) of skill ``k`` (Eqs. vn–ocn)."""
    rows = net.structure.neurons(k)
    p, e = net.params, np.array(errors)
    p.W_V[rows] = e.mean()
    p.W_Vd[rows] = max(cfg.tolerance, cfg.spread * e.std())
    p.W_O[rows] = ctx.mean(axis=0)
    p.W_Od[rows] = np.maximum(cfg.context_band, cfg.spread * ctx.std(axis=0))


def _holds(net: GollumNetwork, k: int, error: float, ctx: np.ndarray) -> bool:
    """The fitting error and the context of a window are inside skill k's bounds."""
    rows = net.structure.neurons(k)
    p = net.params
    value = float(p.W_V[rows][0] + p.W_Vd[rows][0])
    return error <= value and bool(np.all(np.abs(ctx - p.W_O[rows][0]) <= p.W_Od[rows][0]))


def grow_skills(
    net: GollumNetwork,
    bases: np.ndarray,
    u: np.ndarray,
    q: np.ndarray,
    context: np.ndarray,
    windows: list[tuple[int, int]],
    cfg: ImitationConfig,
) -> list[int]:
    """Neurogenesis on fitting error over the demonstration's cycles (module
    doc, step 3); fits each skill's W_M block on its windows. A window no
    skill holds waits (a transient between two parts held by nobody); a
    second in a row grows a skill, and the waiting windows go with the next
    decision. Returns each window's skill."""
    skills: list[list[int]] = [[]]
    owners: list[int] = []
    waiting: list[int] = []
    for i, (a, b) in enumerate(windows):
        ctx = np.median(context[a:b], axis=0)
        errors = [_error(net, k, bases, q, (a, b)) for k in range(net.n_subnetworks)]
        holders = [k for k in range(net.n_subnetworks) if _holds(net, k, errors[k], ctx)]
        if not holders and len(waiting) + 1 < cfg.patience:
            waiting.append(i)
            continue
        k = min(holders, key=errors.__getitem__) if holders else net.grow(int(np.argmin(errors)))
        if k == len(skills):
            skills.append([])
        skills[k] += [*waiting, i]
        owners += [k] * (len(waiting) + 1)
        waiting = []
        _fit_skill(net, k, skills[k], bases, u, q, context, windows, cfg)
    if waiting:  # the demonstration ended on windows nobody holds: its last skill's
        k = owners[-1] if owners else 0
        skills[k] += waiting
        owners += [k] * len(waiting)
        _fit_skill(net, k, skills[k], bases, u, q, context, windows, cfg)
    return owners


def _error(
    net: GollumNetwork, k: int, bases: np.ndarray, q: np.ndarray, w: tuple[int, int]
) -> float:
    """Skill k's fitting error on window ``w`` (worst joint's RMS, rad)."""
    a, b = w
    pred = motor_output(bases[a:b], net.params.W_M[net.structure.neurons(k)], net.output)
    return worst_joint_rms(pred - q[a:b])


def _fit_skill(net, k, owned, bases, u, q, context, windows, cfg) -> None:  # noqa: ANN001
    """W_M of skill k fitted on its windows, then its V, V_δ, O, O_δ."""
    rows = net.structure.neurons(k)
    steps = np.concatenate([np.arange(*windows[j]) for j in owned])
    net.params.W_M[rows] = fit_motor(bases[steps], u[steps], net.params.W_M[rows], cfg.ridge)
    errors = [_error(net, k, bases, q, windows[j]) for j in owned]
    _set_critics(net, k, errors, context[steps], cfg)


# ------------------------------------------------------------------ imitate
Replay = Callable[[GollumNetwork, np.ndarray, int], tuple[np.ndarray, np.ndarray]]
"""(network, context per sample, lead) → (joint angles reached, selected skill)."""


def align(
    tau: float, rings: int, period: float, u: np.ndarray, anchor: int | None = None
) -> tuple[int, list, np.ndarray]:
    """Where the demonstration starts in the ring's cycle.

    Returns the lead (network steps run before the first sample), the
    demonstration's cycles as (start, stop) windows of the ring, and the
    ring's four normalised bases at each sample. The lead is the one, of a
    period's worth, whose cycles each fit the demonstration best on their
    own (the summed residual of the per-window least squares): a ring one
    step out of phase cannot be made up by W_M, since B(t + 1) is no linear
    function of B(t). That residual cannot tell which of the four actions
    comes first (a cycle fits as well rotated by a quarter), so with an
    ``anchor`` (the first change of context: where a part begins, and the
    ring must switch) only leads that start a cycle within an eighth of a
    period of it are tried."""
    n, most = len(u), int(np.ceil(period)) + 1
    bases, starts = ring_run(tau, rings, most + n)
    best = None
    for lead in range(most):
        s = starts - lead
        s = s[(s >= 0) & (s <= n)]
        if anchor is not None and np.min(np.abs(s - anchor), initial=n) > period / 8:
            continue
        windows = list(zip(s[:-1].tolist(), s[1:].tolist(), strict=True))
        r = bases[lead : lead + n]
        cost = sum(_residual(r[a:b], u[a:b]) for a, b in windows)
        if windows and (best is None or cost < best[0]):
            best = (cost, lead, windows, r)
    if best is None:
        raise ValueError("the demonstration is shorter than one ring cycle")
    return best[1], best[2], best[3]


def _residual(r: np.ndarray, u: np.ndarray) -> float:
    """The least-squares residual of u on r."""
    w = np.linalg.lstsq(r, u, rcond=None)[0]
    return float(np.sum(np.square(r @ w - u)))


def start(net: GollumNetwork, context: np.ndarray, lead: int) -> None:
    """Reset ``net`` on the first cue and run it ``lead`` steps: the ring's
    phase at the demonstration's first sample (:func:`align`)."""
    net.reset(context[0])
    for _ in range(lead):
        net.step(context[0])


def premotor_rows(
    net: GollumNetwork, context: np.ndarray, lead: int
) -> tuple[np.ndarray, np.ndarray]:
    """PM/ΣPM at each sample (T × N) and the selected skill, running ``net``
    on ``context`` from :func:`start`."""
    start(net, context, lead)
    rows, selected = [], []
    for c in context:
        net.step(c)
        raw = net.premotor_raw
        rows.append(raw / max(raw.sum(), 1e-9))
        selected.append(net.selected)
    return np.array(rows), np.array(selected)


def segment_scores(demo: Demonstration, q: np.ndarray, selected: np.ndarray) -> list[dict]:
    """Per segment: RMS over its joints and samples, the worst joint's RMS,
    and the skill the network selected most on it."""
    out = []
    for name, a, b in demo.spans():
        err = q[a:b] - demo.q[a:b]
        out.append(
            {
                "segment": name,
                "start": a,
                "stop": b,
                "rms_rad": float(np.sqrt(np.mean(np.square(err)))),
                "worst_joint_rms_rad": worst_joint_rms(err),
                "skill": int(np.bincount(selected[a:b]).argmax()),
            }
        )
    return out


def imitate(
    demo: Demonstration,
    spec: OutputSpec,
    replay: Replay | None = None,
    config: ImitationConfig | None = None,
    tau: float | None = None,
) -> Imitation:
    """Fit a GOLLUM network to ``demo`` (module doc); with ``replay``, refine
    it on the robot until every segment is within the tolerance."""
    cfg = config or ImitationConfig()
    if demo.joint_names != spec.names:
        raise ValueError(
            f"the demonstration's joints {demo.joint_names[:3]}… are not the robot's "
            f"{spec.names[:3]}… ({len(demo.joint_names)} vs {spec.n_joints})"
        )
    t0 = time.perf_counter()
    period = demo_period(demo.q, demo.context)
    tau = tau or match_tau(period, 2)
    has_context = demo.context.shape[1] > 0
    context = demo.context if has_context else np.zeros((demo.n_samples, 1))
    u, q = motor_targets(demo.q, spec), demo.q
    changes = np.flatnonzero(np.any(np.diff(context, axis=0) != 0, axis=1))
    anchor = int(changes[0]) + 1 if changes.size else None
    lead, windows, bases = align(tau, 2, period, u, anchor)
    net = GollumNetwork(context.shape[1], spec, NetworkConfig(tau=tau))
    owners = grow_skills(net, bases, u, q, context, windows, cfg)
    if net.n_subnetworks == 1:  # no branch: the single ring's own timing
        tau = match_tau(period, 1)
        net.retime(tau)
        lead = align(tau, 1, period, u, anchor)[0]
    names = demo.context_names
    if not has_context:  # the taught sequence itself becomes the cue
        net, context = _cued(net, owners, windows, demo.n_samples, cfg)
        names = tuple(f"skill {k}" for k in range(net.n_subnetworks))
    fit_selection(net.params, net.structure)
    starts = [w[0] for w in windows] + [windows[-1][1]]
    context = cues(context, starts, round(cfg.cue_lead * period))
    rows, selected = premotor_rows(net, context, lead)
    prior = net.params.W_M.copy()
    net.params.W_M[:] = fit_motor(rows, u, prior, cfg.ridge)
    fit = Imitation(
        net,
        tau,
        period,
        lead,
        [(a, b, k) for (a, b), k in zip(windows, owners, strict=True)],
        context,
        names,
        selected,
        motor_output(rows, net.params.W_M, spec),
        fit_seconds=time.perf_counter() - t0,
    )
    fit.segments = segment_scores(demo, fit.q_replay, selected)
    if replay is not None:
        _refine(fit, demo, rows, prior, replay, cfg)
    return fit


def cues(context: np.ndarray, starts: list[int], steps: int) -> np.ndarray:
    """The context as the network reads it: each change moved to ``steps``
    samples before the ring's cycle start nearest to it.

    The ring switches skills only at a first neuron, i.e. at a cycle start,
    and a fresh ring's second neuron needs its selection signal I charged to
    fire on time: cued at the moment of the switch, the switching cycle runs
    1–2 steps long and every later cycle trails the demonstration. Cued one
    action (a quarter period) before the cycle start, as a teacher announces
    the next part, the switch keeps the period (measured:
    docs/demonstration.md)."""
    changes = np.flatnonzero(np.any(np.diff(context, axis=0) != 0, axis=1)) + 1
    out = context.copy()
    edges = np.asarray(starts)
    for c in changes:
        at = int(edges[np.argmin(np.abs(edges - c))]) - steps
        lo, hi = sorted((max(at, 0), int(c)))
        out[lo:hi] = context[c] if at < c else context[c - 1]
    return out


def _cued(
    net: GollumNetwork,
    owners: list[int],
    windows: list[tuple[int, int]],
    n: int,
    cfg: ImitationConfig,
) -> tuple[GollumNetwork, np.ndarray]:
    """For a demonstration without context: the network re-made to read a
    one-hot of the owning skill at each sample (held before the first and
    after the last window), each skill's template its own cue."""
    k = net.n_subnetworks
    edges = [w[0] for w in windows[1:]]
    cues = np.eye(k)[[owners[int(np.searchsorted(edges, t, side="right"))] for t in range(n)]]
    p = net.params
    templates = np.repeat(np.eye(k), NEURONS_PER_SUBNETWORK, axis=0)
    params = replace(
        p,
        W_Ip=np.zeros((net.n_neurons, k)),
        W_O=templates,
        W_Od=np.full((net.n_neurons, k), cfg.context_band),
    )
    return GollumNetwork(k, net.output, net.config, net.structure, params), cues


def servo_lag(commanded: np.ndarray, reached: np.ndarray, most: int = 4) -> int:
    """Samples by which the reached joint angles trail the commanded targets
    (the shift that matches them best)."""
    n = len(commanded)
    costs = [np.mean(np.square(reached[d:] - commanded[: n - d])) for d in range(most + 1)]
    return int(np.argmin(costs))


def _refine(
    fit: Imitation,
    demo: Demonstration,
    rows: np.ndarray,
    prior: np.ndarray,
    replay: Replay,
    cfg: ImitationConfig,
) -> None:
    """Iterative learning control on the replay (module doc, step 4): the
    next targets are the commanded ones plus the replay error, advanced by
    the servo lag; only what the network can represent is kept (the refit),
    so nothing accumulates. Keeps the best W_M seen."""
    net, spec = fit.network, fit.network.output
    best = None
    for _ in range(cfg.iterations + 1):
        commanded = motor_output(rows, net.params.W_M, spec)
        q_rep, selected = replay(net, fit.context, fit.lead)
        scores = segment_scores(demo, q_rep, selected)
        worst = max(s["rms_rad"] for s in scores)
        fit.history.append(worst)
        if best is None or worst < best[0]:
            best = (worst, net.params.W_M.copy(), q_rep, selected, scores)
        if worst <= cfg.tolerance:
            break
        lag = servo_lag(commanded, q_rep)
        error = demo.q - q_rep
        error = np.concatenate([error[lag:], np.repeat(error[-1:], lag, axis=0)])
        target = commanded + cfg.gain * error
        net.params.W_M[:] = fit_motor(rows, motor_targets(target, spec), prior, cfg.ridge)
    assert best is not None
    _, net.params.W_M[:], fit.q_replay, fit.selected, fit.segments = best
