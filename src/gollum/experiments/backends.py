"""Where the runs of a sweep execute: a local process pool or Ray.

Every run depends only on its job (config, seed), so both give the same
results (``tests/experiments/test_sweeps.py``). ``local`` is a
:class:`multiprocessing.Pool` whose workers die with their parent; ``ray``
is one Ray task per job (``num_cpus=1``) on a local Ray with ``workers``
CPUs or on the cluster at ``address`` (the ``ray`` extra; run directories
then belong on storage every node mounts: docs/scaling.md).
"""

from __future__ import annotations

import argparse
import os
import platform
from collections.abc import Callable, Iterator
from multiprocessing import Pool
from pathlib import Path
from typing import Any

from gollum.runs import die_with_parent

BACKENDS = ("local", "ray")


def start_all(
    fn: Callable[[Any], Any],
    jobs: list[Any],
    workers: int,
    backend: str = "local",
    address: str | None = None,
) -> Any:  # noqa: ANN401
    """Start ``fn`` on every job; a handle with ``ready()``, ``wait(seconds)``,
    ``get()`` (the results in job order) and ``unordered()`` (each result as
    it finishes)."""
    if backend == "local":
        return _Local(fn, jobs, workers)
    if backend == "ray":
        return _Ray(fn, jobs, workers, address)
    raise ValueError(f"unknown backend {backend!r}; choose one of {list(BACKENDS)}")


def unordered(
    fn: Callable[[Any], Any],
    jobs: list[Any],
    workers: int,
    backend: str = "local",
    address: str | None = None,
) -> Iterator[Any]:
    """``fn`` of every job, each result as it finishes."""
    return start_all(fn, jobs, workers, backend, address).unordered()


def connect(workers: int, address: str | None) -> Any:  # noqa: ANN401 - the ray module
    """Ray, started here with ``workers`` CPUs or joined at ``address`` (once
    per process; a clear error without the ``ray`` extra)."""
    try:
        import ray
    except ImportError:
        raise RuntimeError(
            "--backend ray needs the ray extra: pip install 'gollum-locomotion[ray]'"
        ) from None
    if not ray.is_initialized():
        if address:
            ray.init(address=address, log_to_driver=False)
        else:
            ray.init(num_cpus=workers, include_dashboard=False, log_to_driver=False)
    return ray


class _Local:
    """The process pool."""

    def __init__(self, fn: Callable[[Any], Any], jobs: list[Any], workers: int) -> None:
        self.fn, self.jobs = fn, jobs
        self.pool = Pool(max(1, min(workers, len(jobs))), initializer=die_with_parent)
        self.pending: Any = None

    def _async(self) -> Any:  # noqa: ANN401
        if self.pending is None:
            self.pending = self.pool.map_async(self.fn, self.jobs)
        return self.pending

    def ready(self) -> bool:
        return self._async().ready()

    def wait(self, seconds: float) -> None:
        self._async().wait(seconds)

    def get(self) -> list[Any]:
        try:
            return self._async().get()
        finally:
            self._close()

    def unordered(self) -> Iterator[Any]:
        try:
            yield from self.pool.imap_unordered(self.fn, self.jobs)
        finally:
            self._close()

    def _close(self) -> None:
        self.pool.terminate()  # as `with Pool()`: a stop also ends the workers
        self.pool.join()


class _Ray:
    """One Ray task per job."""

    def __init__(
        self, fn: Callable[[Any], Any], jobs: list[Any], workers: int, address: str | None
    ) -> None:
        self.ray = ray = connect(workers, address)
        task = ray.remote(num_cpus=1)(fn)
        self.refs = [task.remote(job) for job in jobs]

    def ready(self) -> bool:
        done, _ = self.ray.wait(self.refs, num_returns=len(self.refs), timeout=0)
        return len(done) == len(self.refs)

    def wait(self, seconds: float) -> None:
        self.ray.wait(self.refs, num_returns=len(self.refs), timeout=seconds)

    def get(self) -> list[Any]:
        return self.ray.get(self.refs)

    def unordered(self) -> Iterator[Any]:
        left = list(self.refs)
        while left:
            done, left = self.ray.wait(left, num_returns=1)
            yield self.ray.get(done[0])


def add_arguments(parser: Any, workers: bool = True) -> None:  # noqa: ANN401 - an ArgumentParser
    """``--backend``, ``--address`` (and ``--workers``) on a command line."""
    if workers:
        parser.add_argument("--workers", type=int, default=os.cpu_count() or 1)
    parser.add_argument(
        "--backend",
        choices=BACKENDS,
        default="local",
        help="local: a process pool (default); ray: one Ray task per run (the ray extra)",
    )
    parser.add_argument("--address", help="with --backend ray: an existing Ray cluster's address")


def sweep_parser(
    doc: str, json: Path | None = None, seeds: int | None = 5, episodes: int | None = 200
) -> argparse.ArgumentParser:
    """The command line a sweep script (a benchmark) starts with: its
    description (the first line of ``doc``), ``--json`` (default ``json``;
    none: write nothing unless given), ``--seeds`` and ``--episodes`` with
    these defaults (``None``: the script has no such option), and the
    backend's options (:func:`add_arguments`)."""
    parser = argparse.ArgumentParser(description=doc.splitlines()[0])
    parser.add_argument("--json", type=Path, default=json, help="write results here")
    if seeds is not None:
        parser.add_argument("--seeds", type=int, default=seeds)
    if episodes is not None:
        parser.add_argument("--episodes", type=int, default=episodes)
    add_arguments(parser)
    return parser


def machine() -> str:
    """The machine and software a benchmark ran on, as its JSON records it:
    ``x86_64, 2 cores; gollum 0.1.0 (commit …), mujoco 4.0.1, …`` (the
    libraries of :data:`gollum.learning.run_config.SHAPING` and those that shape
    the baselines and statistics, where installed)."""
    from importlib import metadata

    from gollum.learning.run_config import software

    versions = dict(software())
    for name in ("stable-baselines3", "torch", "scikit-learn", "rliable"):
        try:
            versions[name] = metadata.version(name)
        except metadata.PackageNotFoundError:
            continue
    commit = versions.pop("git_commit", "")[:12]
    gollum = f"gollum {versions.pop('gollum')}" + (f" (commit {commit})" if commit else "")
    libraries = ", ".join(f"{k} {v}" for k, v in versions.items())
    return f"{platform.machine()}, {os.cpu_count()} cores; {gollum}, {libraries}"
