"""XAI metrics: sparsity and a post-hoc decision-tree explanation.

One protocol for every controller (paper §Interpretation, Fig. interpretation d–g):

- **Rollouts.** Two rollouts of ``steps`` control steps on the flat floor,
  no learning: the first fits the tree, the second tests it.
- **Sparsity** = 1 / (mean share of hidden neurons with |activation| > 1e−3).
  Hidden neurons: GOLLUM C, B and PM; CPG-RBF the 2 CPG and 40 (current and
  delayed) kernel neurons; a DNN its hidden units.
- **Decision tree** (scikit-learn ``DecisionTreeRegressor``) from the layer
  that feeds the motor output (GOLLUM B, CPG-RBF kernels, DNN last hidden
  layer) to the 18 joint targets. Its size is the fewest leaves (grown
  best-first) whose fidelity R² on the fit rollout reaches 0.95; reported:
  depth, node count, and the fidelity error (MSE between the controller's
  and the tree's joint targets) on the test rollout, with its scale-free
  form, the test R² (MSE is small for a controller that hardly moves).

The rollouts of each kind of controller: :mod:`gollum.interpret.controllers`.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import asdict, dataclass

import numpy as np

ACTIVE = 1e-3
TARGET_R2 = 0.95

Trace = dict[str, np.ndarray]
"""``hidden`` (T × H), ``explain`` (T × E: the tree's inputs), ``action`` (T × 18)."""


@dataclass(frozen=True)
class XaiMetrics:
    """The metrics of one controller."""

    sparsity: float
    active_share: float
    tree_depth: int
    tree_nodes: int
    fidelity_mse: float
    fidelity_r2: float


def sparsity(hidden: np.ndarray) -> tuple[float, float]:
    """(1 / active share, active share) of a T × H activity trace."""
    share = float((np.abs(hidden) > ACTIVE).mean())
    return 1.0 / max(share, 1e-12), share


def fit_tree(fit: Trace, test: Trace, seed: int = 0) -> tuple[int, int, float, float]:
    """(depth, nodes, test MSE, test R²) of the tree with the fewest leaves
    whose fit R² reaches 0.95 (grown best-first, one split at a time)."""
    from sklearn.tree import DecisionTreeRegressor

    x, y = fit["explain"], fit["action"]
    tree = None
    for leaves in range(2, len(x) + 1):
        tree = DecisionTreeRegressor(max_leaf_nodes=leaves, random_state=seed).fit(x, y)
        if tree.score(x, y) >= TARGET_R2 or tree.get_n_leaves() < leaves:
            break  # reached the criterion, or no split is left
    assert tree is not None
    predicted = tree.predict(test["explain"]).reshape(test["action"].shape)
    mse = float(np.mean((predicted - test["action"]) ** 2))
    r2 = float(tree.score(test["explain"], test["action"]))
    return int(tree.get_depth()), int(tree.tree_.node_count), mse, r2


def evaluate(rollout: Callable[[int], Trace]) -> XaiMetrics:
    """The protocol on a controller given as ``rollout(index) -> Trace``."""
    fit, test = rollout(0), rollout(1)
    s, share = sparsity(np.concatenate([fit["hidden"], test["hidden"]]))
    return XaiMetrics(s, share, *fit_tree(fit, test))


def trace(rows: list[tuple[np.ndarray, np.ndarray, np.ndarray]]) -> Trace:
    """A Trace from rows (hidden, tree inputs, joint targets), one per step."""
    return {
        k: np.array([r[i] for r in rows]) for i, k in enumerate(("hidden", "explain", "action"))
    }


def as_dict(m: XaiMetrics) -> dict[str, float]:
    """JSON-ready metrics."""
    return asdict(m)
