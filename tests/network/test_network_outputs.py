"""Outputs, growth, input validation and gradients of the network."""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from hypothesis.extra.numpy import arrays

from gollum.network import GollumNetwork, NetworkConfig, OutputSpec, Structure
from gollum.network.examples import two_skill_network

SPEC = OutputSpec(
    names=("a", "b", "c"),
    gains=np.array([1.5, 1.0, 1.0]),
    offsets=np.array([0.0, -0.4, -0.4]),
    lower=np.array([-0.5, -1.0, -1.2]),
    upper=np.array([0.5, 1.0, 0.0]),
)


def test_zero_motor_weights_give_standing_posture():
    net = GollumNetwork(4, SPEC)
    net.reset()
    for _ in range(50):
        q = net.step(np.random.default_rng(0).normal(size=4))
        np.testing.assert_allclose(q, SPEC.offsets)


finite = st.floats(-1e6, 1e6, allow_nan=False)


@settings(max_examples=60, deadline=None)
@given(
    w_m=arrays(float, (8, 3), elements=finite),
    w_pm=arrays(float, (8, 8), elements=finite),
    fb=arrays(float, (4,), elements=finite),
    steps=st.integers(1, 40),
)
def test_targets_always_inside_limits(w_m, w_pm, fb, steps):
    net = GollumNetwork(4, SPEC)
    net.grow(0)
    net.params.W_M[:] = w_m
    net.params.W_PM[:] = w_pm
    for _ in range(steps):
        q = net.step(fb)
        assert np.all(np.isfinite(q))
        assert np.all(q >= SPEC.lower) and np.all(q <= SPEC.upper)


def test_growth_keeps_existing_outputs_and_copies_source():
    rng = np.random.default_rng(1)
    net = GollumNetwork(4, SPEC)
    net.params.W_M[:] = rng.normal(size=(4, 3))
    net.params.W_O[:] = rng.normal(size=(4, 4))
    net.params.W_V[:] = rng.normal(size=4)
    net.reset()
    twin = GollumNetwork(4, SPEC, params=net.params.copy())
    new = twin.grow(0)
    assert new == 1
    p = twin.params
    for name in ("W_M", "W_O", "W_Od", "W_V", "W_Vd", "W_Ip", "b_Ip"):
        np.testing.assert_array_equal(getattr(p, name)[4:8], getattr(p, name)[0:4])
    np.testing.assert_array_equal(p.W_PM[4:8, 4:8], np.eye(4))
    np.testing.assert_array_equal(p.W_PM[0:4, 4:8], 0.0)
    # the same state of the old ring gives the same outputs after growth
    for _ in range(60):
        net.step(np.zeros(4))
        x = np.zeros(3 * 8)
        for layer in range(3):
            x[8 * layer : 8 * layer + 4] = net.state[4 * layer : 4 * layer + 4]
        twin.state = x
        twin._motor()
        np.testing.assert_allclose(twin.joint_targets, net.joint_targets, rtol=1e-12, atol=1e-12)
        for key in ("V", "O", "O_delta", "V_delta"):
            np.testing.assert_allclose(twin.signals[key], net.signals[key], rtol=1e-12, atol=1e-12)
    # with the old skill selected, the grown network keeps cycling its old ring
    p.b_Ip[:4], p.b_Ip[4:] = 20.0, -20.0
    twin.reset()
    lead = [twin.step(np.zeros(4)) is not None and int(twin.C.argmax()) for _ in range(200)]
    assert set(lead[20:]) == {0, 1, 2, 3}


def test_growth_links_every_first_neuron_to_every_second():
    s = Structure.single().grow().grow()
    assert s.n_subnetworks == 3
    firsts = [0, 4, 8]
    for a in firsts:
        assert [b for b in range(12) if s.kappa[a, b]] == [f + 1 for f in firsts]
    assert s.branches().tolist() == [i in firsts for i in range(12)]
    assert not (s.kappa & s.kappa.T).any(), "no pair linked both ways"


def test_grow_rejects_unknown_source():
    with pytest.raises(ValueError, match="subnetwork 3 out of range"):
        GollumNetwork(4, SPEC).grow(3)


@pytest.mark.parametrize(
    ("fb", "message"),
    [
        (np.zeros(3), "length 4"),
        (np.array([0.0, np.nan, 0.0, 0.0]), r"NaN or Inf at indices \[1\]"),
        (np.array([0.0, 0.0, np.inf, 0.0]), r"NaN or Inf at indices \[2\]"),
    ],
)
def test_bad_feedback_raises_before_any_change(fb, message):
    net = GollumNetwork(4, SPEC)
    net.reset()
    before = net.state
    with pytest.raises(ValueError, match=message):
        net.step(fb)
    np.testing.assert_array_equal(net.state, before)


def test_bad_config_names_the_field():
    with pytest.raises(ValueError, match="NetworkConfig.tau"):
        NetworkConfig(tau=1.5)
    with pytest.raises(ValueError, match="OutputSpec.offsets"):
        OutputSpec(("a",), np.ones(1), np.array([2.0]), -np.ones(1), np.ones(1))


def numeric_gradient(net: GollumNetwork, name: str, idx: tuple[int, int], h: float = 1e-6):
    w = getattr(net.params, name)
    old = w[idx]
    out = []
    for v in (old + h, old - h):
        w[idx] = v
        net._motor()
        out.append(net.signals["M"])
    w[idx] = old
    net._motor()
    return (out[0] - out[1]) / (2 * h)


def test_gradient_magnitudes_match_finite_differences():
    net = two_skill_network()
    net.params.W_PM[4:8, 0:4] = 0.2
    net.reset(np.array([0.2]))
    for _ in range(7):
        net.step(np.array([0.2]))
    rows, cols = net.motor_gradient()
    for k in range(8):
        for j in range(2):
            g = numeric_gradient(net, "W_M", (k, j))
            assert abs(rows[k] * cols[j] - abs(g[j])) < 1e-6
    rows, cols = net.premotor_gradient()
    for i in range(8):
        for k in range(8):
            g = numeric_gradient(net, "W_PM", (i, k))
            assert abs(rows[i] * cols[k] - np.abs(g).sum()) < 1e-6
