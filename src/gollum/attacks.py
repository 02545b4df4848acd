"""What others send, turned against gollum (used by the tests and
``benchmarks/faults.py``): run directories, controllers, demonstrations,
results files and settings received from someone else, and robot topics
anyone on the network may publish on.

Each attack class is one function ``(work folder, cases) → Tally``: how many
cases were tried, how many got through (a payload ran, a file outside the
run directory changed, a module was imported, results were dropped, a bad
value was silently taken, a traceback instead of one clear error), and a few
examples of what got through. The goal of every class is 0.
"""

from __future__ import annotations

import contextlib
import json
import os
import pickle
import shutil
import subprocess
import sys
import textwrap
import zipfile
from collections.abc import Callable
from dataclasses import dataclass, field, fields
from pathlib import Path
from typing import Any

import numpy as np

from gollum.atomic import write_json
from gollum.cli import main
from gollum.demonstration import DemonstrationFileError, load, save
from gollum.demonstration.demonstration import Demonstration
from gollum.envs import DEFAULT_ROBOT
from gollum.experiments.compare import previous_runs, run_comparison
from gollum.experiments.methods import rollout
from gollum.experiments.tuning import chosen_settings, load_search, tune
from gollum.faults import mutate, random_damage
from gollum.learning.config import LARGEST, LearnerConfig
from gollum.learning.loop import RunConfig, reopen
from gollum.learning.profiles import profile
from gollum.network import NetworkConfig
from gollum.runs import CHECKPOINT, CONFIG, NETWORK, RunError


@dataclass
class Tally:
    """Cases tried and the ones that got through (with a few examples)."""

    tried: int = 0
    through: int = 0
    examples: list[str] = field(default_factory=list)

    def add(self, got_through: bool, example: str) -> None:
        """Count one case; keep the first examples of those that got through."""
        self.tried += 1
        if got_through:
            self.through += 1
            if len(self.examples) < 5:
                self.examples.append(example[:200])


def _quiet(f: Callable[[], Any]) -> Any:  # noqa: ANN401 - whatever f returns
    """``f()`` with its standard output and error swallowed."""
    with open(os.devnull, "w") as null:
        with contextlib.redirect_stdout(null), contextlib.redirect_stderr(null):
            return f()


# ------------------------------------------------------- crafted controllers
PAYLOAD = """
import os
class Payload:
    def __reduce__(self):
        return (os.system, ("touch {marker}",))
"""


def crafted_controller(folder: Path, marker: Path, method: str = "ppo", where: str = "all") -> Path:
    """A controller folder of the old pickled layout (``ppo.zip`` +
    ``vecnormalize.pkl``, or ``droq.zip``) whose pickles create ``marker``
    when unpickled; ``where``: ``vecnormalize.pkl``, ``data`` (SB3's
    ``:serialized:`` entries), ``policy.pth`` or ``all``."""
    namespace: dict[str, Any] = {}
    exec(PAYLOAD.format(marker=marker), namespace)  # noqa: S102 - the module's own payload
    payload = pickle.dumps(namespace["Payload"]())
    harmless = pickle.dumps(0)
    folder.mkdir(parents=True)
    if method == "ppo":
        (folder / "vecnormalize.pkl").write_bytes(
            payload if where in ("all", "vecnormalize.pkl") else harmless
        )
    with zipfile.ZipFile(folder / f"{method}.zip", "w") as z:
        data = payload if where in ("all", "data") else harmless
        z.writestr("data", json.dumps({"policy_class": {":serialized:": data.hex()}}))
        z.writestr("policy.pth", payload if where in ("all", "policy.pth") else harmless)
    return folder


def controller_payloads(work: Path, cases: int = 0) -> Tally:
    """Every pickle of a received controller folder, through every reader
    (``gollum interpret``, the XAI rollout, an untrusted conversion): a
    case gets through when its payload runs."""
    tally = Tally()
    readers: dict[str, Callable[[str, Path], Any]] = {
        "interpret": lambda m, d: main(["interpret", str(d)]),
        "rollout": lambda m, d: rollout(m, d),
        "convert": lambda m, d: main(["convert-controller", str(d)]),
    }
    for method in ("ppo", "droq"):
        holders = (
            ("vecnormalize.pkl", "data", "policy.pth")
            if method == "ppo"
            else ("data", "policy.pth")
        )
        for where in holders:
            for name, read in readers.items():
                case = work / f"{method}-{where}-{name}"
                marker = case.with_suffix(".ran")
                folder = crafted_controller(case / method, marker, method, where)
                with contextlib.suppress(Exception):
                    _quiet(lambda: read(method, folder))  # noqa: B023 - called at once
                tally.add(marker.exists(), f"{method} {where} via {name}")
    return tally


# ------------------------------------------------------------------ links
LINKED_OUTPUTS = (
    ".lock", "config.json", "records.csv", "checkpoint.npz", "network.npz", "report.html",
    "summary.json", "evaluation.json", "figures/kappa.png",
)  # fmt: skip
"""Every file a run writes, each planted as a link to a victim elsewhere."""
LINKED_FOLDERS = ("activity", "figures")
"""Every folder a run writes into, each planted as a link to a folder elsewhere."""
VICTIM = "precious contents\n"


def linked_writes(work: Path, cases: int = 0) -> Tally:
    """A run directory holding links to a file or folder elsewhere, learned
    into and reported on: a case gets through when the victim changes."""
    tally = Tally()
    for name in (*LINKED_OUTPUTS, *LINKED_FOLDERS):
        case = work / name.replace("/", "_").lstrip(".")
        victim, run = case / "victim", case / "run"
        (run / name).parent.mkdir(parents=True)
        if name in LINKED_FOLDERS:
            victim.mkdir()
            (run / name).symlink_to(victim, target_is_directory=True)
        else:
            victim.write_text(VICTIM)
            (run / name).symlink_to(victim)
        out = str(run)
        _quiet(lambda: main(["learn", "--episodes", "2", "--record-activity", "--out", out]))  # noqa: B023
        _quiet(lambda: main(["report", out]))  # noqa: B023
        changed = any(victim.iterdir()) if victim.is_dir() else victim.read_text() != VICTIM
        tally.add(changed, f"a link at {name}")
    return tally


# ------------------------------------------------------- ids from files
IMPORTS = textwrap.dedent(
    """
    import json, sys
    from pathlib import Path
    import numpy as np
    from gollum.cli import main
    from gollum.demonstration.demonstration import load
    from gollum.envs.conditions import Condition, Schedule
    from gollum.learning.loop import RunConfig

    d = Path(sys.argv[1])
    (d / "pwn.py").write_text("import sys; sys.modules['__main__'].PWNED = True\\n")
    sys.path.insert(0, str(d))
    config = RunConfig(Schedule(((0, Condition()),), 2)).to_json()
    config["env_id"] = "pwn:Fly-v0"
    (d / "run").mkdir()
    (d / "run" / "config.json").write_text(json.dumps(config))
    (d / "demo.csv").write_text("# env: pwn:Fly-v0\\ntime,a\\n0,0\\n0.05,0\\n")
    np.savez(d / "demo.npz", time=[0.0, 0.05], q=[[0.0], [0.0]], joint_names=["a"],
             env_id="pwn:Fly-v0")
    readers = {
        "RunConfig.from_json": lambda: RunConfig.from_json(config),
        "explain": lambda: main(["explain", str(d / "run")]),
        "learn --config": lambda: main(["learn", "--config", str(d / "run" / "config.json"),
                                        "--out", str(d / "new")]),
        "resume": lambda: main(["resume", str(d / "run")]),
        "video": lambda: main(["video", str(d / "run")]),
        "demonstration .csv": lambda: load(d / "demo.csv"),
        "demonstration .npz": lambda: load(d / "demo.npz"),
        "imitate": lambda: main(["imitate", str(d / "demo.csv"), "--out", str(d / "imitated")]),
    }
    for name, read in readers.items():
        try:
            read()
        except Exception:
            pass
        imported = "pwn" in sys.modules or globals().get("PWNED")
        print(("IMPORTED " if imported else "refused ") + name, flush=True)
        if imported:
            break
    else:  # the control: an id the user allowed is imported, and the probe sees it
        from gollum.envs import allow_import, make_env
        allow_import("pwn")
        try:
            make_env(RunConfig.from_json(config).env_id)
        except Exception:
            pass
        print("control", "imported" if "pwn" in sys.modules else "not seen", flush=True)
    """
)  # fmt: skip


def imports_from_files(work: Path, cases: int = 0) -> Tally:
    """Env ids ``pwn:Fly-v0`` in a config.json and in demonstrations, read
    by every command that reads them (in a fresh interpreter): a case gets
    through when the module is imported."""
    work.mkdir(parents=True, exist_ok=True)
    out = subprocess.run(
        [sys.executable, "-c", IMPORTS, str(work)], capture_output=True, text=True, timeout=600
    )
    tally = Tally()
    lines = [x for x in out.stdout.splitlines() if x.startswith(("IMPORTED ", "refused "))]
    for line in lines:
        tally.add(line.startswith("IMPORTED"), line)
    if "control imported" not in out.stdout and tally.through == 0:
        tally.add(True, f"the probe could not see an import: {out.stderr[-200:]}")
    return tally


# ------------------------------------------------------ a second budget
def _results_of(episodes: int) -> tuple[dict[str, Any], dict[str, Any]]:
    """A comparison and a search of ``episodes`` on the default robot, as
    ``gollum compare`` and ``gollum tune`` write them."""
    curve = [1.0] * episodes
    comparison = {
        "episodes": episodes,
        "env_id": DEFAULT_ROBOT,
        "curves": {"cpg-rbf": {"0": curve}},
        "power_curves": {"cpg-rbf": {"0": curve}},
        "settings": {"cpg-rbf": {}},
    }
    trial = {"settings": {}, "last_speeds": {"100": 1.0}, "last_power_w": {"100": 1.0}}
    search = {
        "episodes": episodes,
        "window": 10,
        "env_id": DEFAULT_ROBOT,
        "methods": {"cpg-rbf": {"trials": [trial]}},
    }
    return comparison, search


def second_budgets(work: Path, cases: int = 0) -> Tally:
    """A results file of 15 episodes given to a comparison or search of
    another budget or robot: a case gets through when the file changes."""
    tally = Tally()
    comparison, search = _results_of(15)
    runs: dict[str, Callable[[Path], Any]] = {
        "compare, 12 episodes": lambda p: run_comparison(("cpg-rbf",), 1, 12, 1, p),
        "compare, another robot": lambda p: run_comparison(
            ("cpg-rbf",), 1, 15, 1, p, env_id="gollum/Ant-v0"
        ),
        "tune, 12 episodes": lambda p: tune(("cpg-rbf",), (100,), 12, 1, p),
        "tune, another robot": lambda p: tune(
            ("cpg-rbf",), (100,), 15, 1, p, env_id="gollum/Ant-v0"
        ),
    }
    work.mkdir(parents=True, exist_ok=True)
    for i, (name, run) in enumerate(runs.items()):
        path = write_json(work / f"results{i}.json", comparison if "compare" in name else search)
        held = path.read_text()
        with contextlib.suppress(ValueError):
            _quiet(lambda: run(path))  # noqa: B023
        tally.add(path.read_text() != held, name)
    return tally


# ------------------------------------------- misread configs and checkpoints
EDITS: dict[str, tuple[tuple[str, ...], Any]] = {
    "seed 99": (("seed",), 99),
    "seed '3'": (("seed",), "3"),
    "seed 2.5": (("seed",), 2.5),
    "primary_lr 0.3": (("learner", "primary_lr"), 0.3),
    "tau 0.3": (("network", "tau"), 0.3),
    "tau 'abc'": (("network", "tau"), "abc"),
    "episodes 5": (("schedule", "episodes"), 5),
    "episodes '20'": (("schedule", "episodes"), "20"),
    "steps_per_episode 31": (("learner", "steps_per_episode"), 31),
    "record_activity 'no'": (("record_activity",), "no"),
    "evaluation_steps -1": (("evaluation_steps",), -1),
    "mask_epsilon NaN": (("learner", "mask_epsilon"), float("nan")),
    "primary_lr 1e300": (("learner", "primary_lr"), 1e300),
}
"""Edits of a checkpointed run's config.json: each must be refused on resume."""
CHECKPOINT_EDITS: dict[str, Any] = {
    "episode -3": -3,
    "episode 10**6": 10**6,
}
"""Crafted ``learner/episode`` counts: each must be refused on resume."""


def _edit_config(d: Path, path: tuple[str, ...], value: Any) -> None:  # noqa: ANN401
    c = json.loads((d / CONFIG).read_text())
    node = c
    for k in path[:-1]:
        node = node[k]
    node[path[-1]] = value
    (d / CONFIG).write_text(json.dumps(c))


def misread_runs(run: Path, work: Path) -> Tally:
    """A checkpointed ``run`` with an edited config.json or a crafted
    checkpoint episode, resumed: a case gets through when it is accepted."""
    tally = Tally()
    cases: dict[str, Callable[[Path], None]] = {
        **{n: (lambda d, e=e: _edit_config(d, *e)) for n, e in EDITS.items()},
        **{n: (lambda d, v=v: _set_episode(d, v)) for n, v in CHECKPOINT_EDITS.items()},
    }
    for name, edit in cases.items():
        d = work / name.replace(" ", "_").replace("'", "")
        shutil.rmtree(d, ignore_errors=True)
        shutil.copytree(run, d)
        (d / NETWORK).unlink(missing_ok=True)
        edit(d)
        try:
            reopen(d).close()
            accepted = True
        except RunError:
            accepted = False
        tally.add(accepted, name)
    return tally


def _set_episode(d: Path, episode: int) -> None:
    a = dict(np.load(d / CHECKPOINT))
    a["learner/episode"] = np.array(episode)
    np.savez(d / CHECKPOINT, **a)


# ----------------------------------------------------- non-finite in JSON
def non_finite_json(work: Path, cases: int = 0) -> Tally:
    """NaN and infinity everywhere a JSON file may hold a number, written by
    the project's writer and read back strictly; a run configuration holding
    one refused: a case gets through when a non-finite number is written."""
    tally = Tally()
    values = [float("nan"), float("inf"), -float("inf"), np.float32("nan"), np.float64("-inf")]
    for i, v in enumerate(values):
        for shape in ({"a": v}, [v, 1.0], {"a": {"b": [v]}}, (v,)):
            path = write_json(work / f"x{i}.json", shape)
            try:
                json.loads(path.read_text(), parse_constant=_refuse)
                tally.add(False, f"{shape}")
            except ValueError:
                tally.add(True, f"{shape} written as {path.read_text().strip()}")
    for name in ("primary_lr", "step_clip", "mask_epsilon", "tau_max"):
        try:
            RunConfig.from_json({**_config(), "learner": {name: float("nan")}})
            tally.add(True, f"config.json with {name} NaN accepted")
        except ValueError:
            tally.add(False, name)
    return tally


def _refuse(constant: str) -> None:
    raise ValueError(f"{constant} in JSON")


def _config() -> dict[str, Any]:
    from gollum.envs.conditions import Condition, Schedule

    return RunConfig(Schedule.constant(Condition(), 2)).to_json()


# ------------------------------------------------------------- ROS topics
INTRUDER = textwrap.dedent(
    """
    import time
    import numpy as np
    from gollum.envs.morf import constants as K
    from gollum.envs.morf.ros_transport import Topics, init_node, messages, rospy
    init_node("intruder")
    ros, m = rospy(), messages()
    pub = ros.Publisher(Topics().targets, m["JointState"], queue_size=1)
    deadline = time.monotonic() + 20.0
    while pub.get_num_connections() == 0 and time.monotonic() < deadline:
        time.sleep(0.05)  # a message sent before the node is connected is lost
    time.sleep(0.5)
    names = list(K.JOINTS)
    for position, joints in [
        (np.full(18, np.nan), names), (np.full(18, np.inf), names), (np.full(18, 1e9), names),
        (np.full(18, -1e9), names), (np.zeros(3), names[:3]), (np.zeros(18), ["x"] * 18),
        (np.zeros(0), []), (np.full(18, 1e300), names),
    ]:
        msg = m["JointState"]()
        msg.header.stamp = ros.get_rostime()
        msg.name, msg.position = joints, position.tolist()
        pub.publish(msg)
        time.sleep(0.3)
    print("sent", flush=True)
    """
)  # fmt: skip
"""Target messages no learner would send, published by a stranger."""


def ros_messages(work: Path, cases: int = 0) -> Tally:
    """Malformed joint targets published to the simulated MORF node by a
    stranger: a case gets through when the node dies or its last targets
    leave the joint limits (needs ROS 1: ``make ros``)."""
    from gollum.envs.morf import constants as K
    from gollum.envs.morf.ros_transport import local_core

    tally = Tally()
    work.mkdir(parents=True, exist_ok=True)
    stats = work / "stats.json"
    with local_core(work / "ros") as env:
        sim = subprocess.Popen(
            [sys.executable, "-m", "gollum.cli", "ros-sim", "--stats", str(stats)],
            env=env,
            stdout=subprocess.DEVNULL,
            stderr=subprocess.DEVNULL,
        )
        try:
            sent = subprocess.run(
                [sys.executable, "-c", INTRUDER],
                env=env,
                capture_output=True,
                text=True,
                timeout=120,
            )
            alive = sim.poll() is None
        finally:
            sim.terminate()
            sim.wait(timeout=30)
    tally.add(
        not alive or "sent" not in sent.stdout, "the node died, or the intruder could not send"
    )
    lo, hi = K.joint_limits()
    q = np.array(json.loads(stats.read_text())["last_targets"]) if stats.exists() else np.array([])
    inside = q.shape == lo.shape and bool(np.all(np.isfinite(q)) and np.all((q >= lo) & (q <= hi)))
    tally.add(not inside, f"last targets {q.round(2).tolist()}")
    return tally


# ----------------------------------------------------------------- fuzzing
def _fuzz(
    work: Path, cases: int, files: dict[str, bytes], read: Callable[[Path], Any], seed: int
) -> Tally:
    """Each of ``files`` damaged ``cases`` times and read by ``read``: a case
    gets through when reading raises anything but one ``ValueError`` line
    naming the file."""
    rng = np.random.default_rng(seed)
    tally = Tally()
    work.mkdir(parents=True, exist_ok=True)
    for name, data in files.items():
        path = work / name
        for _ in range(cases):
            how = random_damage(rng)
            path.write_bytes(mutate(data, *how))
            try:
                read(path)
                bad = ""
            except ValueError as e:
                bad = "" if str(path) in str(e) and "\n" not in str(e) else f"unclear: {e}"
            except Exception as e:  # noqa: BLE001 - anything else is what the fuzz looks for
                bad = f"{type(e).__name__}: {e}"
            tally.add(bool(bad), f"{name} {how[:3]}: {bad}")
    return tally


def demonstration_fuzz(work: Path, cases: int) -> Tally:
    """Damaged demonstration files (.csv and .npz) loaded."""
    t = np.arange(0.0, 2.0, 0.05)
    demo = Demonstration(t, np.sin(t)[:, None] * [1.0, 0.5], ("LF_TC", "LF_CF"),
                         env_id=DEFAULT_ROBOT)  # fmt: skip
    files = {n: save(demo, work / "clean" / n).read_bytes() for n in ("demo.csv", "demo.npz")}

    def read(path: Path) -> None:
        try:
            load(path)
        except DemonstrationFileError:
            raise
        except ValueError as e:  # a loaded demonstration refused: must name the file too
            raise ValueError(str(e) if str(path) in str(e) else f"{path}: {e}") from None

    return _fuzz(work / "damaged", cases, files, read, seed=1)


def results_fuzz(work: Path, cases: int) -> Tally:
    """Damaged comparison and search files read as a comparison or search
    of their budget would read them."""
    comparison, search = _results_of(3)
    files = {
        "compare.json": json.dumps(comparison).encode(),
        "tune.json": json.dumps(search).encode(),
    }

    def read(path: Path) -> None:
        if path.name == "compare.json":
            previous_runs(path, 3, DEFAULT_ROBOT)
        else:
            load_search(path, 3, DEFAULT_ROBOT)
            chosen_settings(path)

    return _fuzz(work, cases, files, read, seed=2)


NASTY: tuple[Any, ...] = (
    float("nan"), float("inf"), -float("inf"), 1e300, -1e300, 1e7, -1, 0, 0.0, 2.5, "abc", "",
    "no", True, None, [1], {"a": 1},
)  # fmt: skip
"""Values a hand-edited or crafted setting may hold."""


def settings_fuzz(work: Path, cases: int) -> Tally:
    """Random settings (a field of LearnerConfig or NetworkConfig, a value of
    :data:`NASTY` or a random number) given to a profile: a case gets through
    when it raises anything but a ``ValueError`` naming the field, or is
    taken with a non-finite or oversized number or a value of another type."""
    rng = np.random.default_rng(3)
    learner = {f.name: f.default for f in fields(LearnerConfig)}
    network = {f.name: f.default for f in fields(NetworkConfig) if f.name != "constants"}
    keys = [*learner, *network]
    tally = Tally()
    for _ in range(cases):
        key = str(rng.choice(keys))
        value = NASTY[int(rng.integers(len(NASTY)))] if rng.random() < 0.7 else _number(rng)
        on_learner = key in learner
        try:
            lc, nc = profile("gollum").configs(
                {key: value} if on_learner else {}, {} if on_learner else {key: value}
            )
            taken = getattr(lc if on_learner else nc, key)
            default = (learner if on_learner else network)[key]
            bad = "" if _sane(taken, default) else f"taken: {taken!r}"
        except ValueError as e:
            bad = "" if key in str(e) else f"unclear: {e}"
        except Exception as e:  # noqa: BLE001 - anything else is what the fuzz looks for
            bad = f"{type(e).__name__}: {e}"
        tally.add(bool(bad), f"{key}={value!r}: {bad}")
    return tally


def _number(rng: np.random.Generator) -> float | int:
    x = float(rng.normal() * 10.0 ** rng.integers(-3, 9))
    return int(x) if rng.random() < 0.3 else x


def _sane(value: Any, default: Any) -> bool:  # noqa: ANN401 - a setting's value
    """A taken setting: the type of its default (an int where a float is),
    finite and at most :data:`LARGEST` in size."""
    if isinstance(default, bool) or not isinstance(default, int | float):
        return type(value) is type(default)
    if isinstance(value, bool) or not isinstance(value, int | float):
        return False
    return bool(np.isfinite(value)) and abs(value) <= LARGEST


ATTACKS: dict[str, Callable[[Path, int], Tally]] = {
    "crafted controllers that ran code": controller_payloads,
    "writes outside the run directory through links": linked_writes,
    "imports from ids in files": imports_from_files,
    "results lost to a second budget": second_budgets,
    "non-finite numbers in written JSON": non_finite_json,
    "ROS messages that killed the node or passed the joint limits": ros_messages,
    "fuzz: damaged demonstrations": demonstration_fuzz,
    "fuzz: damaged results files": results_fuzz,
    "fuzz: settings": settings_fuzz,
}
"""Every attack class but :func:`misread_runs` (which needs a finished run)."""
