"""The compiled step (numba) against the NumPy step, its reference: the same
network, fed the same feedback, gives the same signals to rounding."""

import subprocess
import sys

import numpy as np
import pytest

from gollum.network import SIGNALS, GollumNetwork, NetworkConfig, OutputSpec

TOLERANCE = 1e-9


def twins(k: int, seed: int, smoothing: float) -> list[GollumNetwork]:
    """The same random network of ``k`` subnetworks, on the NumPy step and
    on the compiled one: grown from random sources, each ring at its own τ,
    random selection, motor and supplementary weights."""
    rng = np.random.default_rng(seed)
    sources = [int(rng.integers(i + 1)) for i in range(k - 1)]
    taus = rng.uniform(0.1, 0.5, k)
    out = OutputSpec(
        tuple(f"j{i}" for i in range(5)),
        gains=rng.uniform(0.5, 2.0, 5),
        offsets=rng.uniform(-0.3, 0.3, 5),
        lower=np.full(5, -0.6),  # tighter than the tanh: the targets are clipped
        upper=np.full(5, 0.6),
    )
    nets = []
    for compiled in (False, True):
        net = GollumNetwork(6, out, NetworkConfig(selection_smoothing=smoothing), compiled=compiled)
        for source in sources:
            net.grow(source)
        net.set_taus(taus)
        draw = np.random.default_rng(seed + 1)
        p = net.params
        p.W_Ip[:] = draw.normal(0, 2, p.W_Ip.shape)
        p.b_Ip[:] = draw.normal(0, 1, p.b_Ip.shape)
        p.W_M[:] = draw.normal(0, 0.5, p.W_M.shape)
        p.W_PM[:] += draw.normal(0, 0.1, p.W_PM.shape) * (draw.random(p.W_PM.shape) < 0.1)
        nets.append(net)
    return nets


@pytest.mark.parametrize(("k", "smoothing"), [(1, 0), (2, 0), (3, 5), (9, 0), (16, 20), (64, 0)])
def test_the_compiled_step_computes_what_the_numpy_step_computes(k, smoothing):
    reference, compiled = twins(k, seed=k, smoothing=smoothing)
    feedback = np.random.default_rng(0).normal(0, 1.5, (300, 6))
    selected = set()
    for t, fb in enumerate(feedback):
        if t == 150:  # growth in the middle of a run: both grow the same ring
            for net in (reference, compiled):
                net.grow(k // 2)
        q = [net.step(fb) for net in (reference, compiled)]
        np.testing.assert_allclose(q[1], q[0], rtol=0, atol=TOLERANCE, err_msg=f"step {t}")
        assert compiled.selected == reference.selected, f"step {t}"
        for name in ("C", "B", "I", "M", "PM", "I_prime"):
            a, b = reference.signals[name], compiled.signals[name]
            np.testing.assert_allclose(b, a, rtol=0, atol=TOLERANCE, err_msg=f"{name}, step {t}")
        selected.add(reference.selected)
    assert compiled.deadlocks == reference.deadlocks
    assert k == 1 or len(selected) > 1, "the feedback must move the selection"
    assert set(compiled.signals) == set(SIGNALS)


def test_the_compiled_step_warms_up_unlocks_and_refuses_what_the_numpy_step_does():
    reference, compiled = twins(4, seed=3, smoothing=0)
    np.testing.assert_allclose(compiled.reset(), reference.reset(), rtol=0, atol=TOLERANCE)
    np.testing.assert_allclose(compiled.state, reference.state, rtol=0, atol=TOLERANCE)
    held = np.zeros(3 * reference.n_neurons)
    held[[0, 2, 5]] = 1.0  # three C neurons on: a deadlock, restarted at the selected ring
    for net in (reference, compiled):
        net.state = held
        net.step(np.zeros(6))
    assert compiled.deadlocks == reference.deadlocks == 1
    np.testing.assert_allclose(compiled.state, reference.state, rtol=0, atol=TOLERANCE)
    for net in (reference, compiled):
        net.params.W_M[2, 1] = np.nan
        net.state = np.full(3 * net.n_neurons, 0.3)  # every basis on: W_M's row 2 counts
    errors = []
    for net in (reference, compiled):
        with pytest.raises(ValueError, match="not finite") as e:
            net.step(np.zeros(6))
        errors.append(str(e.value))
    assert errors[0] == errors[1] and "W_M" in errors[0]


def _in_a_fresh_process(code: str, **env: str) -> subprocess.CompletedProcess:
    return subprocess.run(
        [sys.executable, "-c", code], capture_output=True, text=True, env=env | _base_env()
    )


def _base_env() -> dict[str, str]:
    import os

    return {k: v for k, v in os.environ.items() if k != "GOLLUM_COMPILED"}


NEW_NETWORK = (
    "from gollum.network import GollumNetwork, OutputSpec\n"
    "net = GollumNetwork(3, OutputSpec.uniform(2))\n"
    "print('compiled' if net.compiled else 'numpy')\n"
)


def test_gollum_compiled_chooses_the_step_for_every_network_of_a_process():
    assert GollumNetwork(3, OutputSpec.uniform(2), compiled=False).compiled is False
    runs = {v: _in_a_fresh_process(NEW_NETWORK, GOLLUM_COMPILED=v) for v in ("1", "0", "maybe")}
    assert runs["1"].stdout.strip() == "compiled", runs["1"].stderr
    assert runs["0"].stdout.strip() == "numpy", runs["0"].stderr
    assert "GOLLUM_COMPILED must be 1 or 0, got 'maybe'" in runs["maybe"].stderr


def test_without_numba_the_compiled_step_says_what_to_install():
    done = _in_a_fresh_process(
        "import sys; sys.modules['numba'] = None\n" + NEW_NETWORK, GOLLUM_COMPILED="1"
    )
    assert done.returncode == 1
    assert "GOLLUM_COMPILED=1 needs numba: pip install 'gollum-locomotion[compiled]'" in done.stderr
