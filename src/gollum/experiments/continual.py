"""Continual-learning metrics from frozen evaluations (Continual World's, adapted).

Continual World (Wołczyk et al., NeurIPS 2021) evaluates every task with the
weights frozen after each new one, giving a performance matrix
R[segment][condition], and reports average performance, forgetting and
forward transfer. Here a segment is one stretch of a schedule on one
condition (:mod:`gollum.learning.evaluate` writes the matrix to each run's
``evaluation.json``); R is the mean frozen reward per step. Per run:

- ``average_performance``: mean over the conditions of the final row;
- ``forgetting``: per condition met before the last segment,
  (best R at a segment end since its first segment − final R) ÷ that best,
  averaged over those conditions (negative: it got better; a condition whose
  best is not positive is left out: nothing was learned to forget);
- ``forgetting_pooled`` (``benchmarks/continual.py``, from the stored
  matrices): the same drops and bests summed before dividing, Σ (best −
  final) ÷ Σ best, so a condition barely learned cannot dominate the mean
  of ratios (``forgetting_pooled_speed``: in progress);
- ``forward_transfer``: per condition, (AUC − AUC_ref) ÷ (R_ref − AUC_ref),
  AUC the mean training reward over the condition's first segment, AUC_ref
  that of a run learning the condition from scratch for as long (the
  ``isolated`` variant) and R_ref its final frozen reward — Continual World's
  (AUC − AUC_b) ÷ (1 − AUC_b) with the reference's final reward in place of
  the maximal success rate 1, since a reward has no fixed maximum;
- ``average_speed_cm_s`` and ``forgetting_speed``: the same two in progress
  (cm/s along the command) instead of the reward;
- ``forward_transfer_difference`` (``benchmarks/continual.py``): AUC −
  AUC_ref, the same comparison as a plain difference of mean training
  rewards (steady where R_ref − AUC_ref is small and the ratio swings);
- ``selection_accuracy``: share of evaluation steps on which the I layer
  selects the subnetwork that had learned the condition (active at the end
  of the last episode on it), over every evaluated cell with such a skill;
- ``growths``, ``reuses``, ``false_growths`` (a growth on a condition already
  learned: the schedule's first condition, a condition met in an earlier
  segment, or one already grown for);
- ``recovery``: over the segments returning to a condition met before, the
  share in which a training episode among the first 5 reaches 90 % of the
  condition's best frozen progress so far, with no growth in them;
- ``stalled_episodes``, ``deadlocks``: the ring's health
  (:mod:`gollum.learning.health`): episodes with a stalled step, and the
  C-layer deadlocks the network restarted (absent from runs older than
  the count);
- ``final_speed_cm_s``: the final row's progress per condition.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from gollum.envs.conditions import Condition, Schedule
from gollum.learning.evaluate import Evaluation, Evaluations, segment_ends
from gollum.runs import Records

RECOVERY_EPISODES = 5
RECOVERY_SHARE = 0.9


@dataclass(frozen=True)
class Segment:
    """One stretch of a schedule: its condition, first episode, end (exclusive)."""

    condition: Condition
    start: int
    end: int


def segments(schedule: Schedule) -> list[Segment]:
    """The schedule's segments in order."""
    ends = segment_ends(schedule)
    return [Segment(c, s, e) for (s, c), e in zip(schedule.changes, ends, strict=True)]


def first_segment(schedule: Schedule, condition: Condition) -> int:
    """Index of the first segment on ``condition``."""
    return next(i for i, s in enumerate(segments(schedule)) if s.condition == condition)


def average_performance(r: np.ndarray) -> float:
    """Mean of the final row of R."""
    return float(np.nanmean(r[-1]))


def _best_and_final(
    r: np.ndarray, schedule: Schedule, conditions: list[Condition]
) -> list[tuple[float, float]]:
    """(best R at a segment end since its first segment, final R) of every
    condition met before the last segment whose best is positive."""
    last = len(r) - 1
    pairs = []
    for j, c in enumerate(conditions):
        first = first_segment(schedule, c)
        if first < last and (best := float(np.nanmax(r[first:last, j]))) > 0:
            pairs.append((best, float(r[last, j])))
    return pairs


def forgetting(r: np.ndarray, schedule: Schedule, conditions: list[Condition]) -> float:
    """Mean relative drop from each condition's best to its final R (see module)."""
    drops = [(best - final) / best for best, final in _best_and_final(r, schedule, conditions)]
    return float(np.mean(drops)) if drops else float("nan")


def pooled_forgetting(r: np.ndarray, schedule: Schedule, conditions: list[Condition]) -> float:
    """Σ (best − final) ÷ Σ best over the conditions :func:`forgetting`
    counts: a condition barely learned weighs as little as it was learned,
    where in the mean of relative drops a best of 1 cm/s lost to 0.2 counts
    80 %, as much as a gait of 40 cm/s lost to 8."""
    pairs = _best_and_final(r, schedule, conditions)
    best = sum(b for b, _ in pairs)
    return (best - sum(f for _, f in pairs)) / best if pairs else float("nan")


def selection_accuracy(evaluations: Evaluations) -> float:
    """Share of evaluation steps on the subnetwork that learned the condition."""
    shares = [
        cell.selected[owner]
        for row, owners in zip(evaluations.results, evaluations.owners, strict=True)
        for cell, owner in zip(row, owners, strict=True)
        if owner is not None and owner < len(cell.selected)
    ]
    return float(np.mean(shares)) if shares else float("nan")


def growth_counts(records: Records, schedule: Schedule) -> dict[str, int]:
    """Growths, reuses and false growths (see module) of one run."""
    events = records.text("growth/event")
    learned = {schedule.at(0)}
    first_end: dict[Condition, int] = {}
    for s in segments(schedule):
        first_end.setdefault(s.condition, s.end)
    false = 0
    for e, event in enumerate(events):
        c = schedule.at(e)
        if e >= first_end[c]:
            learned.add(c)
        if event == "grow":
            false += c in learned
            learned.add(c)
    return {
        "growths": events.count("grow"),
        "reuses": events.count("reuse"),
        "false_growths": false,
    }


def ring_health(records: Records) -> dict[str, int]:
    """Episodes with a stalled step, and C-layer deadlocks restarted, in one
    run (each left out where the records lack its column: a CPG-RBF has no
    ring, older runs no deadlock count)."""
    out = {}
    if records.has("health/stalled_steps"):
        out["stalled_episodes"] = int((records.column("health/stalled_steps") > 0).sum())
    if records.has("health/deadlocks"):
        out["deadlocks"] = int(records.column("health/deadlocks").sum())
    return out


def recovery(records: Records, evaluations: Evaluations, schedule: Schedule) -> float:
    """Share of returns to a known condition recovered within 5 episodes
    without a growth (see module); NaN if the schedule never returns."""
    speed, events = records.column("learn/speed_cm_s"), records.text("growth/event")
    progress = evaluations.matrix("speed_cm_s")
    hits = []
    for i, s in enumerate(segments(schedule)):
        j = evaluations.conditions.index(s.condition)
        if i == first_segment(schedule, s.condition) or i == 0:
            continue
        best = float(np.nanmax(progress[first_segment(schedule, s.condition) : i, j]))
        window = slice(s.start, s.start + RECOVERY_EPISODES)
        grew = "grow" in events[window]
        hits.append(not grew and float(speed[window].max()) >= RECOVERY_SHARE * best)
    return float(np.mean(hits)) if hits else float("nan")


def first_segment_auc(records: Records, schedule: Schedule, condition: Condition) -> float:
    """Mean training reward over the first segment on ``condition``."""
    s = segments(schedule)[first_segment(schedule, condition)]
    return float(records.column("learn/reward")[s.start : s.end].mean())


def forward_transfer(auc: float, auc_ref: float, final_ref: float) -> float:
    """(AUC − AUC_ref) ÷ (R_ref − AUC_ref) (see module); NaN without room."""
    room = final_ref - auc_ref
    return (auc - auc_ref) / room if room > 1e-9 else float("nan")


def run_metrics(
    evaluations: Evaluations, records: Records | None, schedule: Schedule
) -> dict[str, Any]:
    """Every metric of one run but forward transfer (it needs the reference)."""
    r = evaluations.matrix("reward")
    out: dict[str, Any] = {
        "average_performance": average_performance(r),
        "forgetting": forgetting(r, schedule, evaluations.conditions),
        "average_speed_cm_s": average_performance(evaluations.matrix("speed_cm_s")),
        "forgetting_speed": forgetting(
            evaluations.matrix("speed_cm_s"), schedule, evaluations.conditions
        ),
        "selection_accuracy": selection_accuracy(evaluations),
        "final_speed_cm_s": {
            c.label: float(v)
            for c, v in zip(
                evaluations.conditions, evaluations.matrix("speed_cm_s")[-1], strict=True
            )
        },
    }
    if records is not None:
        out.update(growth_counts(records, schedule) | ring_health(records))
        out["recovery"] = recovery(records, evaluations, schedule)
    return out


def isolated_schedule(schedule: Schedule, condition: Condition) -> Schedule:
    """``condition``'s segments of ``schedule`` back to back, as one run of
    their total length (a change point at each segment end, so its frozen
    evaluations fall where the sequence's do)."""
    lengths = [s.end - s.start for s in segments(schedule) if s.condition == condition]
    starts = np.concatenate([[0], np.cumsum(lengths)[:-1]]).astype(int)
    return Schedule(tuple((int(s), condition) for s in starts), int(sum(lengths)))


def isolated_matrix(
    schedule: Schedule, conditions: list[Condition], runs: dict[Condition, Evaluations]
) -> Evaluations:
    """R[segment][condition] of the ``isolated`` variant: each condition's
    own network as of the sequence's segment end (NaN before it is met)."""
    blank = Evaluation(float("nan"), float("nan"), ())
    rows, owners, ends = [], [], []
    done = dict.fromkeys(conditions, 0)
    for s in segments(schedule):
        done[s.condition] += 1
        row = [runs[c].results[done[c] - 1][0] if done[c] else blank for c in conditions]
        rows.append(row)
        owners.append([0 if done[c] else None for c in conditions])
        ends.append(s.end)
    return Evaluations(list(conditions), ends, rows, owners)
