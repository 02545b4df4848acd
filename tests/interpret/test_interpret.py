"""Behaviour model, XAI metrics, merging and retiming."""

import json

import numpy as np

from gollum.interpret.behavior_model import explain, to_dot
from gollum.interpret.metrics import fit_tree, sparsity
from gollum.interpret.modify import merge, retime
from gollum.network import GollumNetwork, OutputSpec, fit_selection
from gollum.network.examples import LEVEL, SLOPE, two_skill_network


def test_behavior_model_names_the_triggering_feedback(tmp_path):
    net = two_skill_network()
    net.set_taus(np.array([0.18, 0.4]))
    model = explain(net, tmp_path, ("pitch",))
    slow, fast = model["skills"]
    assert (slow["tau"], fast["tau"]) == (0.18, 0.4) and slow["cycle_steps"] > fast["cycle_steps"]
    switches = [t for t in model["transitions"] if t["from_skill"] != t["to_skill"]]
    assert {(t["from"], t["to"]) for t in switches} == {(0, 5), (4, 1)}
    up = next(t for t in switches if t["to_skill"] == 1)
    assert up["trigger"][0]["feedback"] == "pitch" and up["trigger"][0]["weight"] > 0
    down = next(t for t in switches if t["to_skill"] == 0)
    assert down["trigger"][0]["weight"] < 0
    assert model["skills"][1]["template"]["pitch"] == SLOPE
    assert "C0 -> C5" in to_dot(model)
    for suffix in ("json", "dot", "png"):
        assert (tmp_path / f"behavior_model.{suffix}").exists()
    assert json.loads((tmp_path / "behavior_model.json").read_text()) == model


def test_sparsity_and_tree_on_known_signals():
    s, share = sparsity(np.array([[1.0, 0.0, 0.0, 0.0], [0.0, 1.0, 0.0, 0.0]]))
    assert share == 0.25 and s == 4.0
    t = np.arange(200)
    x = np.stack([(t % 4 == k).astype(float) for k in range(4)], axis=1)
    y = x @ np.array([[0.1], [0.3], [-0.2], [0.0]])
    depth, nodes, mse, r2 = fit_tree({"explain": x, "action": y}, {"explain": x, "action": y})
    assert depth <= 3 and nodes <= 7 and mse <= 0.05 * y.var() and r2 >= 0.95


def skill_network(template: float, pattern: np.ndarray) -> GollumNetwork:
    net = GollumNetwork(1, OutputSpec.uniform(2, limit=1.0))
    net.params.W_M[:] = pattern
    net.params.W_O[:] = template
    fit_selection(net.params, net.structure)
    return net


def run(net, fb, steps):
    return [(net.step(np.array([fb])), net.C.argmax()) for _ in range(steps)]


def test_merged_network_reproduces_each_source_in_its_condition():
    level = skill_network(LEVEL, np.array([[0.5, 0], [0, 0.5], [-0.5, 0], [0, -0.5]]))
    slope = skill_network(SLOPE, np.array([[0.2, 0.6], [-0.6, 0.2], [-0.2, -0.6], [0.6, -0.2]]))
    merged = merge(level, slope)
    assert merged.n_subnetworks == 2

    def same_outputs(source, block, fb):
        for _ in range(30):
            merged.step(np.array([fb]))
            x = merged.state
            source.state = np.concatenate([x[block], x[block + 8], x[block + 16]])
            source._motor()
            # equal up to the ≈1e-6 sigmoid tails of the silent ring
            np.testing.assert_allclose(merged.joint_targets, source.joint_targets, atol=2e-3)

    # level floor: the level ring runs, with the level network's outputs
    merged.reset(np.array([LEVEL]))
    assert {int(k) for _, k in run(merged, LEVEL, 80)} == {0, 1, 2, 3}
    same_outputs(level, np.arange(0, 4), LEVEL)
    # slope: activity moves into the merged ring, whose outputs are the slope skill's
    out = run(merged, SLOPE, 120)
    assert {int(k) for _, k in out[-40:]} == {4, 5, 6, 7}
    same_outputs(slope, np.arange(4, 8), SLOPE)


def test_retime_changes_the_gait_frequency():
    net = two_skill_network()
    periods = []
    for tau in (0.12, 0.18, 0.3):
        fast = retime(net, tau)
        fast.reset(np.array([LEVEL]))
        lead = np.array([k for _, k in run(fast, LEVEL, 300)])
        onsets = np.flatnonzero((lead[1:] == 0) & (lead[:-1] != 0))
        periods.append(np.diff(onsets).mean())
    assert periods[0] > periods[1] > periods[2]
    np.testing.assert_array_equal(retime(net, 0.3).params.W_M, net.params.W_M)
