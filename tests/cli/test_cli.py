"""The command line, every subcommand at a tiny budget."""

import json
from pathlib import Path

import pytest

from gollum.cli import main


@pytest.fixture(scope="module")
def demo_dir(tmp_path_factory):
    out = tmp_path_factory.mktemp("cli") / "demo"
    assert main(["demo", "--episodes", "6", "--out", str(out)]) == 0
    return out


def test_demo_learns_and_writes_report_and_figures(demo_dir):
    assert (demo_dir / "report.html").stat().st_size > 50_000
    for name in (
        "learning_curve",
        "value",
        "observation",
        "kappa",
        "skills",
        "supplementary",
        "neural_activity",
        "neural_activity_two_skills",
        "health",
    ):
        assert (demo_dir / "figures" / f"{name}.png").exists()
    summary = json.loads((demo_dir / "summary.json").read_text())
    assert summary["episodes"] == 6
    assert summary["health"] == {"stalled_steps": 0, "never_active": 0}
    page = (demo_dir / "report.html").read_text()
    assert "Ring health: 0 step(s)" in page
    assert page.count("<img ") == len(list((demo_dir / "figures").glob("*.png")))
    assert 'alt="The layers of the trained network walking' in page and "gollum 0." in page


def test_learn_report_video_resume(tmp_path, demo_dir):
    run = tmp_path / "run"
    assert (
        main(
            [
                "learn",
                "--terrain",
                "gravel",
                "--episodes",
                "3",
                "--out",
                str(run),
                "--set",
                "replay=4",
            ]
        )
        == 0
    )
    assert json.loads((run / "config.json").read_text())["learner"]["replay"] == 4
    assert main(["report", str(run)]) == 0
    assert main(["video", str(demo_dir), "--seconds", "0.5", "--out", str(tmp_path / "v.gif")]) == 0
    assert (tmp_path / "v.gif").stat().st_size > 1000
    assert (
        main(
            [
                "video",
                str(demo_dir),
                "--seconds",
                "0.3",
                "--activity",
                "--out",
                str(tmp_path / "a.gif"),
            ]
        )
        == 0
    )
    import imageio.v2 as imageio

    frame = imageio.mimread(tmp_path / "a.gif")[0]
    assert frame.shape[1] == 720, "robot (480) beside the activity strip (240)"
    assert main(["resume", str(run)]) == 0  # already finished: nothing more, no error


def test_experiment_over_seeds_and_results(tmp_path):
    runs = tmp_path / "runs"
    assert (
        main(
            [
                "experiment",
                "slopes",
                "--seeds",
                "2",
                "--episodes",
                "4",
                "--workers",
                "2",
                "--runs",
                str(runs),
                "--record-activity",
            ]
        )
        == 0
    )
    (parent,) = runs.iterdir()
    aggregate = json.loads((parent / "aggregate.json").read_text())
    assert aggregate["seeds"] == [0, 1]
    seed_run = sorted(p for p in parent.iterdir() if p.is_dir())[0]
    assert len(list((seed_run / "activity").glob("episode_*.npz"))) == 4
    assert main(["activity", str(seed_run), "--episodes", "2:3"]) == 0
    assert (parent / "learning_curve.png").exists()
    # the committed benchmarks but the league's (its section and figures:
    # tests/experiments/test_continual_metrics.py)
    bench = tmp_path / "benchmarks"
    bench.mkdir()
    for f in (Path(__file__).parents[2] / "benchmarks" / "results").glob("*.json"):
        if f.name != "continual.json":
            (bench / f.name).write_bytes(f.read_bytes())
    assert main(["results", "--runs", str(runs)]) == 2, "no benchmarks folder beside the runs"
    assert main(["results", "--runs", str(runs), "--benchmarks", str(bench)]) == 0
    text = (runs / "results.md").read_text()  # the default: inside the runs directory
    assert "| claim | paper | measured | p |" in text and "| droq |" in text


def test_sim(tmp_path):
    assert main(["sim", "--terrain", "thin_mat", "--seconds", "0.5"]) == 0


@pytest.mark.parametrize(
    "argv",
    [
        ["learn", "--terrain", "lava", "--episodes", "1"],
        ["learn", "--set", "primary_lr=-1", "--episodes", "1"],
        ["learn", "--set", "nonsense", "--episodes", "1"],
        ["resume", "/nonexistent/run"],
        ["report", "/nonexistent/run"],
        ["sim", "--frozen", "XX9"],
    ],
)
def test_bad_arguments_give_one_line_and_nonzero_exit(argv, capsys):
    assert main(argv) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and err[0].startswith("gollum: error:")


def test_bad_choice_is_rejected_by_argparse():
    with pytest.raises(SystemExit) as e:
        main(["experiment", "moon"])
    assert e.value.code == 2


def test_explain_merge_retime_interpret(tmp_path, demo_dir):
    assert main(["explain", str(demo_dir), "--out", str(tmp_path / "bm")]) == 0
    assert (tmp_path / "bm" / "behavior_model.dot").exists()
    net = str(demo_dir / "network.npz")
    assert main(["merge", net, net, "--out", str(tmp_path / "m.npz")]) == 0
    assert (
        main(["retime", str(tmp_path / "m.npz"), "--tau", "0.25", "--out", str(tmp_path / "r.npz")])
        == 0
    )
    from gollum.network import load

    merged, fast = load(tmp_path / "m.npz"), load(tmp_path / "r.npz")
    assert merged.n_subnetworks == 2 and list(fast.taus) == [0.25, 0.25]
    one = str(tmp_path / "one.npz")
    assert (
        main(["retime", str(tmp_path / "m.npz"), "--tau", "0.3", "--skill", "1", "--out", one]) == 0
    )
    assert list(load(one).taus) == [merged.taus[0], 0.3]
    assert main(["interpret", net]) == 0
    assert main(["merge", net, net, "--skills", "5", "--out", str(tmp_path / "x.npz")]) == 2


def test_tune_compare_and_interpret_at_a_tiny_budget(tmp_path):
    """tune → compare --settings → interpret --compare on the saved controllers."""
    tuned = tmp_path / "tune.json"
    tiny = ["--methods", "gollum,cpg-rbf", "--episodes", "10", "--workers", "2"]
    assert main(["tune", *tiny, "--seeds", "100", "--out", str(tuned)]) == 0
    grid = json.loads(tuned.read_text())["methods"]
    for entry in grid.values():
        assert len(entry["trials"]) == 4 and entry["complete"]
        best = max(entry["trials"], key=lambda t: t["score"])
        assert entry["chosen"] == best["settings"]

    out = tmp_path / "cmp.json"
    assert (
        main(["compare", *tiny, "--seeds", "2", "--out", str(out), "--settings", str(tuned)]) == 0
    )
    result = json.loads(out.read_text())
    assert result["seeds"] == 2 and set(result["speed_cm_s"]) == {"gollum", "cpg-rbf"}
    assert set(result["speed_cm_s"]["gollum"]["10"]) == {"mean", "min", "max"}
    assert result["settings"]["gollum"] == grid["gollum"]["chosen"]
    assert out.with_suffix(".png").exists()

    saved = tmp_path / "cmp_controllers"
    xai = tmp_path / "xai"
    argv = ["interpret", "--compare", "--controllers", str(saved), "--methods", "gollum,cpg-rbf"]
    assert main([*argv, "--seeds", "2", "--out", str(xai)]) == 0
    metrics = json.loads((xai / "xai_compare.json").read_text())["metrics"]
    assert set(metrics) == {"GOLLUM", "CPG-RBF"} and len(metrics["GOLLUM"]["sparsity"]) == 2
    assert sorted(p.name for p in saved.iterdir()) == [
        "cpg-rbf_seed0",
        "cpg-rbf_seed1",
        "gollum_seed0",
        "gollum_seed1",
    ]  # nothing trained again

    stored = json.loads((xai / "xai_compare.json").read_text())
    stored["metrics"]["GOLLUM"]["tree_depth"] = [99, 99]  # marks metrics kept, not remeasured
    (xai / "xai_compare.json").write_text(json.dumps(stored))
    argv[-1] = "cpg-rbf"
    assert main([*argv, "--seeds", "2", "--out", str(xai)]) == 0
    again = json.loads((xai / "xai_compare.json").read_text())
    assert again["metrics"]["GOLLUM"]["tree_depth"] == [99, 99]
    assert again["metrics"]["CPG-RBF"] == metrics["CPG-RBF"]
    assert again["controllers"] == {"GOLLUM": str(saved), "CPG-RBF": str(saved)}
    assert main(["interpret", str(saved / "cpg-rbf_seed1")]) == 0
    assert main(["interpret", str(tmp_path)]) == 2


def test_interpret_compare_trains_and_rolls_out_on_the_robot_given(tmp_path, capsys):
    """--env reaches the XAI comparison: missing controllers are trained on
    that robot, and metrics of another robot are not kept as this one's."""
    from gollum.network import load

    saved, xai = tmp_path / "controllers", tmp_path / "xai"
    argv = ["interpret", "--compare", "--controllers", str(saved), "--seeds", "1"]
    argv += ["--episodes", "3", "--out", str(xai)]
    amputated = ["--env", "gollum/MORF-amputated-v0"]
    assert main([*argv, *amputated, "--methods", "gollum,cpg-rbf"]) == 0
    assert load(saved / "gollum_seed0" / "network.npz").output.n_joints == 12
    assert json.loads((xai / "xai_compare.json").read_text())["env_id"] == amputated[1]
    assert main([*argv, "--methods", "cpg-rbf"]) == 2, "MORF's metrics over the amputated's"
    assert "holds the XAI metrics of 1 seed(s) of 3 episodes on gollum/MORF-amputated-v0" in (
        capsys.readouterr().err
    )
    argv[-1] = str(tmp_path / "xai_morf")
    assert main([*argv, "--methods", "cpg-rbf"]) == 2, "the amputated GOLLUM kept for MORF"


def test_an_interrupted_tuning_resumes_to_the_same_result(tmp_path):
    from gollum.experiments.tuning import tune

    out = tmp_path / "tune.json"
    full = tune(("cpg-rbf",), (3,), episodes=8, workers=1, out=out)
    cut = json.loads(out.read_text())
    cut["methods"]["cpg-rbf"]["trials"][2]["last_speeds"] = {}
    out.write_text(json.dumps(cut))
    assert tune(("cpg-rbf",), (3,), episodes=8, workers=1, out=out) == full


def test_recorded_activity_of_a_stretch_of_episodes(tmp_path):
    run = tmp_path / "run"
    assert main(["learn", "--episodes", "3", "--out", str(run), "--record-activity"]) == 0
    assert len(list((run / "activity").glob("episode_*.npz"))) == 3
    assert main(["activity", str(run), "--episodes", "1:2"]) == 0
    assert (run / "figures" / "activity_1-2.png").exists()
    assert main(["activity", str(run), "--episodes", "2:7"]) == 2


def test_a_changed_grid_keeps_the_runs_it_still_holds_and_drops_the_rest(tmp_path, monkeypatch):
    from dataclasses import replace

    from gollum.experiments import methods, tuning

    def grid(g):
        monkeypatch.setitem(methods.METHODS, "cpg-rbf", replace(methods.CPG_RBF, grid=g))

    out = tmp_path / "tune.json"
    grid({("sigma0", "h"): ((0.02, 10.0), (0.04, 20.0))})
    first = tuning.tune(("cpg-rbf",), (3,), episodes=8, workers=1, out=out)["methods"]["cpg-rbf"]
    assert [t["settings"] for t in first["trials"]] == [
        {"sigma0": 0.02, "h": 10.0},
        {"sigma0": 0.04, "h": 20.0},
    ]
    stored = json.loads(out.read_text())
    stored["methods"]["cpg-rbf"]["trials"][1]["last_speeds"] = {"3": 123.0}  # marks a kept run
    out.write_text(json.dumps(stored))
    grid({"sigma0": (0.04, 0.03), "h": (20.0,)})
    second = tuning.tune(("cpg-rbf",), (3,), episodes=8, workers=1, out=out)["methods"]["cpg-rbf"]
    assert [t["settings"] for t in second["trials"]] == [
        {"sigma0": 0.04, "h": 20.0},
        {"sigma0": 0.03, "h": 20.0},
    ]
    assert second["trials"][0]["last_speeds"] == {"3": 123.0}
    assert second["trials"][1]["last_speeds"].keys() == {"3"}


def test_version(capsys):
    from gollum import __version__

    with pytest.raises(SystemExit) as e:
        main(["--version"])
    assert e.value.code == 0 and capsys.readouterr().out.strip() == f"gollum {__version__}"


def test_demo_keeps_the_previous_demo(tmp_path, capsys):
    out = tmp_path / "demo"
    assert main(["demo", "--episodes", "2", "--out", str(out)]) == 0
    (out / "mine.txt").write_text("written next to the demo")
    assert main(["demo", "--episodes", "2", "--out", str(out)]) == 0
    (kept,) = [p for p in tmp_path.iterdir() if p.name.startswith("demo-")]
    assert (kept / "mine.txt").exists() and (out / "report.html").exists()
    assert f"the previous demo was kept in {kept}" in capsys.readouterr().out


def test_set_reaches_the_network_and_a_config_repeats_a_run(tmp_path):
    first, again = tmp_path / "first", tmp_path / "again"
    argv = ["learn", "--episodes", "3", "--set", "tau=0.25", "--set", "replay=4"]
    assert main([*argv, "--out", str(first)]) == 0
    config = json.loads((first / "config.json").read_text())
    assert config["network"]["tau"] == 0.25 and config["learner"]["replay"] == 4
    assert config["software"]["gollum"]
    assert main(["learn", "--config", str(first / "config.json"), "--out", str(again)]) == 0
    from gollum.faults import records_without_times

    assert records_without_times(first) == records_without_times(again)
    assert (
        main(["learn", "--episodes", "2", "--set", "no_such=1", "--out", str(tmp_path / "x")]) == 2
    )


def test_tensorboard_gets_every_record_field_as_scalars(tmp_path):
    from tensorboard.backend.event_processing.event_accumulator import EventAccumulator

    from gollum.runs import Records

    run = tmp_path / "run"
    assert (
        main(["learn", "--episodes", "4", "--out", str(run), "--tensorboard", str(tmp_path / "tb")])
        == 0
    )
    logs = list((tmp_path / "tb").iterdir())
    assert [p.name for p in logs] == ["run"]
    events = EventAccumulator(str(logs[0]))
    events.Reload()
    tags = events.Tags()["scalars"]
    assert {"learn/speed_cm_s", "growth/value_gap", "contrib/primary/0"} <= set(tags)
    speed = [e.value for e in events.Scalars("learn/speed_cm_s")]
    assert [e.step for e in events.Scalars("learn/speed_cm_s")] == [0, 1, 2, 3]
    expected = Records.load(run).column("learn/speed_cm_s")
    assert speed == pytest.approx(expected, rel=1e-6)
    from tensorboard.plugins.hparams import plugin_data_pb2

    content = events.SummaryMetadata("_hparams_/session_start_info").plugin_data.content
    session = plugin_data_pb2.HParamsPluginData.FromString(content).session_start_info
    assert session.hparams["seed"].number_value == 0
    assert session.hparams["learner.encoding"].string_value == "gait"


def _wandb_history(run_dir):
    """The history rows of the run's offline W&B file: wandb's datastore is the
    LevelDB log format (a 7-byte file header, then 32 KiB blocks of records
    with a 7-byte header: crc32, length, type) holding protobuf Records."""
    import struct

    from wandb.proto import wandb_internal_pb2 as pb

    (path,) = run_dir.glob("wandb/offline-run-*/run-*.wandb")
    data, pos, block, parts, rows = path.read_bytes(), 7, 32768, b"", []
    while pos + 7 <= len(data):
        if block - pos % block < 7:
            pos += block - pos % block
            continue
        _, length, kind = struct.unpack("<IHB", data[pos : pos + 7])
        chunk, pos = data[pos + 7 : pos + 7 + length], pos + 7 + length
        if kind == 0:
            break
        parts = chunk if kind in (1, 2) else parts + chunk
        if kind in (1, 4):
            record = pb.Record()
            record.ParseFromString(parts)
            if record.WhichOneof("record_type") == "history":
                items = record.history.item
                rows.append(
                    {i.key or "/".join(i.nested_key): json.loads(i.value_json) for i in items}
                )
    return rows


def test_wandb_gets_every_record_field_offline(tmp_path, monkeypatch):
    from gollum.runs import Records

    monkeypatch.setenv("WANDB_SILENT", "true")
    monkeypatch.delenv("WANDB_MODE", raising=False)  # offline by default
    run = tmp_path / "run"
    assert main(["learn", "--episodes", "3", "--out", str(run), "--wandb", "gollum-test"]) == 0
    rows = _wandb_history(run)
    assert [r["_step"] for r in rows] == [0, 1, 2]
    assert [r["learn/speed_cm_s"] for r in rows] == pytest.approx(
        list(Records.load(run).column("learn/speed_cm_s"))
    )
    assert "contrib/primary/0" in rows[0] and "condition" not in rows[0]


def test_results_refresh_only_the_benchmark_sections(tmp_path, capsys):
    """`gollum results --benchmarks-only` rewrites the sections read from the
    benchmark JSONs and keeps the ones read from runs that are not here."""
    bench = tmp_path / "benchmarks"
    bench.mkdir()
    repo = Path(__file__).parents[2] / "benchmarks" / "results"
    for name in ("compare_flat.json", "compare_flat_tuned.json"):  # numbers and names as settings
        (bench / name).write_text((repo / name).read_text())
    out = tmp_path / "results.md"
    kept = "# Results\n\n| claim | paper | measured | p |\n| flat | ≈ 10 | 17.5 | |\n"
    pointer = "\nWhere this falls short of the paper, and why: [analysis](results_analysis.md).\n"
    out.write_text(kept + "\n## Flat floor: stale\n\nstale\n" + pointer)
    args = ["results", "--out", str(out), "--benchmarks", str(bench), "--benchmarks-only"]
    assert main(args) == 0
    text = out.read_text()
    assert text.startswith(kept) and "stale" not in text
    assert "| method | settings | seeds | episode 100 | episode 200 | p (200) | power (W)" in text
    assert "| gollum | tau.sigma 0.06, encoding gait |" in text
    assert text.endswith(pointer)
    (tmp_path / "empty.md").write_text("# nothing here\n")
    assert main([*args[:1], "--out", str(tmp_path / "empty.md"), *args[3:]]) == 2
    assert main([*args[:1], "--out", str(tmp_path / "missing" / "results.md"), *args[3:]]) == 2
    assert "run `gollum results` without it first" in capsys.readouterr().err


@pytest.mark.parametrize(
    "argv, named",
    [
        (["compare", "--seeds", "0"], "--seeds"),
        (["experiment", "flat", "--scale", "nan"], "--scale"),
        (["learn", "--episodes", "-5"], "--episodes"),
        (["experiment", "flat", "--workers", "0"], "--workers"),
    ],
)
def test_bad_counts_and_scales_name_the_option_and_its_valid_form(argv, named, capsys):
    with pytest.raises(SystemExit) as stop:
        main(argv)
    err = capsys.readouterr().err
    assert stop.value.code == 2 and named in err and ("whole number" in err or "> 0" in err)


def test_an_empty_episode_range_is_one_clear_line(tmp_path, capsys):
    assert main(["activity", str(tmp_path), "--episodes", "5:3"]) == 2
    assert "A <= B" in capsys.readouterr().err


@pytest.mark.parametrize(
    "content, said",
    [
        ("[1, 2]", "expected a JSON object"),
        ("garbage{", "not readable JSON"),
        ('{"a": 1}', "schedule"),
    ],
)
def test_a_bad_config_file_is_one_line_naming_the_file(tmp_path, capsys, content, said):
    bad = tmp_path / "settings.json"
    bad.write_text(content)
    assert main(["learn", "--config", str(bad), "--out", str(tmp_path / "run")]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and str(bad) in err[0] and said in err[0]
    assert main(["learn", "--config", str(tmp_path / "none.json")]) == 2
    assert "no such file" in capsys.readouterr().err


def test_a_body_whose_observation_part_spans_several_signals_learns_and_reports(tmp_path):
    """Pusher's observation_structure names a slice: each of its signals
    gets its own name (tip_minus_object/0 …) in the records and figures."""
    out = tmp_path / "pusher"
    assert main(["learn", "--env", "gollum/Pusher-v0", "--episodes", "2", "--out", str(out)]) == 0
    header = (out / "records.csv").read_text().splitlines()[0].split(",")
    assert {f"obs/tip_minus_object/{i}/actual" for i in range(3)} <= set(header)
    assert (out / "report.html").exists()
