"""``summary.json`` of a run: headline numbers per condition segment; the
mean / min / max spread every summary over seeds uses, and the speed at
marks every comparison reports."""

from __future__ import annotations

import json
from collections.abc import Iterable, Iterator, Sequence
from contextlib import contextmanager
from pathlib import Path
from typing import Any

import numpy as np

from gollum.atomic import write_json
from gollum.runs import Records

WINDOW = 10
"""Episodes averaged for a figure at an episode mark (or a segment's start or end)."""


def read_results(path: Path) -> dict[str, Any]:
    """The JSON object of the results file ``path`` (a comparison, a search,
    a benchmark); a ``ValueError`` naming the file if it is not one."""
    try:
        value = json.loads(Path(path).read_text())
    except (OSError, UnicodeDecodeError, ValueError) as e:
        raise ValueError(f"{path}: not a readable results file ({e}); give another --out") from None
    if not isinstance(value, dict):
        raise ValueError(f"{path}: not a results file (a JSON object); give another --out")
    return value


@contextmanager
def reading(path: Path) -> Iterator[None]:
    """Turn what a results file of the wrong shape breaks (a missing key, a
    list where a table was) into one ``ValueError`` naming the file."""
    try:
        yield
    except (KeyError, TypeError, AttributeError, ValueError, IndexError) as e:
        what = f"no {e}" if isinstance(e, KeyError) else str(e)
        raise ValueError(
            f"{path}: not a results file this gollum wrote ({what}); give another --out"
        ) from None


def refuse_other_budget(out: Path, episodes: int, env_id: str, default_env: str) -> None:
    """Raise ``ValueError`` if the results file ``out`` holds results of
    another budget or robot: writing this run's there would drop them. The
    message names both and what to do (another ``--out``)."""
    if not out.exists():
        return
    old = read_results(out)
    held = (old.get("episodes"), old.get("env_id", default_env))
    if held != (episodes, env_id):
        raise ValueError(
            f"{out} holds results of {held[0]} episodes on {held[1]}; writing {episodes} "
            f"episodes on {env_id} there would drop them: give another --out (or move it away)"
        )


def spread(values: Sequence[float] | np.ndarray, digits: int | None = None) -> dict[str, float]:
    """Mean, min and max of ``values`` (e.g. one figure over seeds), rounded
    to ``digits`` if given."""
    v = np.asarray(values, dtype=float)
    stats = {"mean": float(v.mean()), "min": float(v.min()), "max": float(v.max())}
    return stats if digits is None else {k: round(x, digits) for k, x in stats.items()}


def at_marks(
    curves: np.ndarray, marks: Iterable[int], digits: int | None = None
) -> dict[str, dict[str, float]]:
    """Episode mark → the :func:`spread` over seeds (the rows of ``curves``,
    one value per episode) of the mean of the ``WINDOW`` episodes before it;
    marks past the curves' end are left out."""
    a = np.asarray(curves, dtype=float)
    return {
        str(m): spread(a[:, m - WINDOW : m].mean(axis=1), digits) for m in marks if m <= a.shape[1]
    }


def segments(rec: Records) -> list[dict[str, Any]]:
    """Per stretch of one condition: its episodes and mean reward/speed at
    its start and end (first and last ``WINDOW`` episodes)."""
    changes = rec.changes() + [(len(rec), "")]
    reward, speed = rec.column("learn/reward"), rec.column("learn/speed_cm_s")
    out = []
    for (start, label), (stop, _) in zip(changes[:-1], changes[1:], strict=True):
        w = min(WINDOW, stop - start)
        out.append(
            {
                "condition": label,
                "start": start,
                "stop": stop,
                "reward_first": float(reward[start : start + w].mean()),
                "reward_last": float(reward[stop - w : stop].mean()),
                "speed_first_cm_s": float(speed[start : start + w].mean()),
                "speed_last_cm_s": float(speed[stop - w : stop].mean()),
                "skills": sorted({int(a) for a in rec.column("growth/active")[start:stop]}),
            }
        )
    return out


def summarise(run_dir: str | Path) -> dict[str, Any]:
    """Compute and write ``summary.json``; return it."""
    rec = Records.load(run_dir)
    speed = rec.column("learn/speed_cm_s")
    summary = {
        "episodes": len(rec),
        "final_speed_cm_s": float(speed[-WINDOW:].mean()),
        "final_reward": float(rec.column("learn/reward")[-WINDOW:].mean()),
        "speed_cm_s_at": {
            str(e): float(speed[e - WINDOW : e].mean()) for e in (50, 100, 200) if e <= len(rec)
        },
        "subnetworks": int(rec.column("growth/n_subnetworks")[-1]),
        "growth": [{"episode": e, "event": k, "subnetwork": s} for e, k, s in rec.growth()],
        "segments": segments(rec),
        "falls": int(rec.column("env/falls").sum()),
        "wall_s": float(rec.column("time/episode_s").sum()),
    }
    if "health/stalled_steps" in rec.rows[0]:
        summary["health"] = {
            "stalled_steps": int(rec.column("health/stalled_steps").sum()),
            "never_active": int(rec.column("health/never_active")[-1]),
        }
    write_json(Path(run_dir, "summary.json"), summary)
    return summary


def headline(run_dir: Path) -> dict[str, Any]:
    """The figures ``gollum summary`` shows of one run: robot, episodes,
    speed at episodes 50 / 100 / 200 and at the end (cm/s, the mean of the
    ``WINDOW`` episodes before), power then (W), skills grown, falls."""
    from gollum.runs import read_config

    rec = Records.load(run_dir)
    speed, power = rec.column("learn/speed_cm_s"), rec.column("learn/power_w")
    marks = [m for m in (50, 100, 200) if m <= len(rec)]
    return {
        "run": run_dir.name,
        "robot": str(read_config(run_dir).get("env_id", "?")),
        "episodes": len(rec),
        **{f"cm/s@{m}": float(speed[m - WINDOW : m].mean()) for m in marks},
        "cm/s final": float(speed[-WINDOW:].mean()),
        "power_w": float(power[-WINDOW:].mean()),
        "growths": sum(kind == "grow" for _, kind, _ in rec.growth()),
        "falls": int(rec.column("env/falls").sum()),
    }


def summary_table(run_dirs: Sequence[Path]) -> str:
    """:func:`headline` of every run as a text table; for several runs, a
    last row with the mean and its 95 % confidence interval (Student's t)
    of every figure the runs share."""
    from scipy import stats

    rows = [headline(Path(d)) for d in run_dirs]
    keys = [k for k in rows[0] if all(k in r for r in rows)]
    text = [list(map(str, keys))]
    for r in rows:
        text.append([f"{r[k]:.2f}" if isinstance(r[k], float) else str(r[k]) for k in keys])
    if len(rows) > 1:
        last = ["mean [95% CI]", "", ""]
        for k in keys[3:]:
            v = np.array([r[k] for r in rows], dtype=float)
            half = stats.t.ppf(0.975, len(v) - 1) * v.std(ddof=1) / np.sqrt(len(v))
            last.append(f"{v.mean():.2f} [{v.mean() - half:.2f}, {v.mean() + half:.2f}]")
        text.append(last)
    widths = [max(len(row[i]) for row in text) for i in range(len(keys))]
    return "\n".join(
        "  ".join(c.ljust(w) for c, w in zip(row, widths, strict=True)) for row in text
    )
