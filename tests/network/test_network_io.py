"""Save/load identity, atomicity and clear errors."""

import numpy as np
import pytest

from gollum.network import NetworkConfig, NetworkFileError, load, save
from gollum.network.examples import pitch_schedule, two_skill_network


def trajectory(net, fb):
    return np.array([net.step(f) for f in fb])


@pytest.mark.parametrize("smoothing", [0.0, 22.0])
def test_save_load_gives_identical_trajectory(tmp_path, smoothing):
    net = two_skill_network(NetworkConfig(selection_smoothing=smoothing))
    fb = pitch_schedule(200, 50, 120)
    net.reset(fb[0])
    trajectory(net, fb[:37])
    path = save(net, tmp_path / "net.npz")
    clone = load(path)
    assert clone.config == net.config and clone.output == net.output
    np.testing.assert_array_equal(clone.structure.kappa, net.structure.kappa)
    np.testing.assert_array_equal(trajectory(net, fb[37:]), trajectory(clone, fb[37:]))


def test_each_skills_tau_is_saved_and_old_files_walk_at_the_configs(tmp_path):
    net = two_skill_network()
    net.set_taus(np.array([0.18, 0.31]))
    np.testing.assert_array_equal(load(save(net, tmp_path / "net.npz")).taus, [0.18, 0.31])
    with np.load(tmp_path / "net.npz") as f:
        older = {k: f[k] for k in f.files if k != "param/tau"}  # a file from before τ per skill
    np.savez(tmp_path / "old.npz", **older)
    np.testing.assert_array_equal(load(tmp_path / "old.npz").taus, [0.18, 0.18])


def test_deterministic():
    fb = pitch_schedule(150, 30, 90)
    runs = []
    for _ in range(2):
        net = two_skill_network()
        net.reset(fb[0])
        runs.append(trajectory(net, fb))
    np.testing.assert_array_equal(*runs)


def test_corrupted_file_is_a_clear_error(tmp_path):
    path = save(two_skill_network(), tmp_path / "net.npz")
    data = path.read_bytes()
    path.write_bytes(data[: len(data) // 2])
    with pytest.raises(NetworkFileError, match="unreadable network file"):
        load(path)


def test_missing_and_foreign_files(tmp_path):
    with pytest.raises(NetworkFileError, match="no such network file"):
        load(tmp_path / "nothing.npz")
    foreign = tmp_path / "foreign.npz"
    np.savez(foreign, meta=np.array('{"format": "other"}'))
    with pytest.raises(NetworkFileError, match="not a GOLLUM network file"):
        load(foreign)


def test_incompatible_version_and_shapes(tmp_path):
    from gollum.network.io import network_arrays

    arrays = network_arrays(two_skill_network())
    arrays["meta"] = np.array(str(arrays["meta"]).replace('"version": 1', '"version": 99'))
    np.savez(tmp_path / "v99.npz", **arrays)
    with pytest.raises(NetworkFileError, match="version 99 is not supported"):
        load(tmp_path / "v99.npz")
    arrays = network_arrays(two_skill_network())
    arrays["param/W_M"] = arrays["param/W_M"][:3]
    np.savez(tmp_path / "bad.npz", **arrays)
    with pytest.raises(NetworkFileError, match="W_M has shape"):
        load(tmp_path / "bad.npz")


def test_no_temporary_files_left(tmp_path):
    save(two_skill_network(), tmp_path / "net.npz")
    assert [p.name for p in tmp_path.iterdir()] == ["net.npz"]
