"""The book's executed notebooks, kept between builds; the stale ones run in parallel.

The store is jupyter-cache's (Jupyter Book's): it matches a notebook by a hash of its code
cells (sources and metadata) and kernelspec, and keeps the executed notebook, outputs and
metadata (widget state included). Markdown is not part of that hash: editing prose
re-renders a page without re-executing it. Every notebook imports the package and runs on
the installed releases, so each hash of the package's source and of the environment (the
Python, every installed distribution's version) has its own store, ``<root>/<key>/``;
opening it removes the others, which can no longer match.
"""

from __future__ import annotations

import hashlib
import importlib.metadata
import multiprocessing
import os
import shutil
import sys
import time
from collections.abc import Callable, Iterator
from concurrent.futures import Future, ProcessPoolExecutor, as_completed
from pathlib import Path

import nbformat
from jupyter_cache import get_cache  # type: ignore[import-untyped]
from jupyter_cache.base import CacheBundleIn  # type: ignore[import-untyped]
from jupyter_cache.cache.main import JupyterCacheBase  # type: ignore[import-untyped]

#: The package whose source keys the store: the notebooks run it.
PACKAGE = Path(__file__).parent
#: The notebook metadata a cached notebook brings back (jupyter-cache's default, named here
#: because the pages need each: the kernel, the language for highlighting, the widget state).
CACHED_METADATA = ("kernelspec", "language_info", "widgets")

Execute = Callable[[nbformat.NotebookNode, Path], nbformat.NotebookNode]
Executed = tuple[nbformat.NotebookNode, float]  # the notebook run, and how long it took (s)


class NotebookFailed(Exception):
    """A notebook did not run to its end (a cell raised or timed out, or the kernel died)."""


def source_key(package: Path) -> str:
    """A hash of every file under ``package`` (relative paths and contents, ``__pycache__`` left out)."""
    digest = hashlib.sha256()
    files = sorted(p.relative_to(package) for p in package.rglob("*") if p.is_file())
    for rel in (f for f in files if "__pycache__" not in f.parts):
        digest.update(rel.as_posix().encode() + b"\0" + hashlib.sha256((package / rel).read_bytes()).digest())
    return digest.hexdigest()[:16]


def environment_key() -> str:
    """A hash of the Python version and every installed distribution's name and version (a
    new lock's releases execute the notebooks again)."""
    found = sorted(f"{d.metadata['Name']}=={d.version}".lower() for d in importlib.metadata.distributions())
    return hashlib.sha256("\n".join([sys.version, *found]).encode()).hexdigest()[:16]


def store_key() -> str:
    """The key of the store the notebooks' runs are kept in: the package's source and the environment."""
    return hashlib.sha256(f"{source_key(PACKAGE)}:{environment_key()}".encode()).hexdigest()[:16]


def open_store(root: Path) -> JupyterCacheBase:
    """The store for the package's current source in this environment, ``root/<key>``;
    other keys' stores are removed.

    A folder per key, rather than the key mixed into jupyter-cache's notebook hash, keeps to
    jupyter-cache's API and lets no stale notebook outlive a change to the package or to the
    releases it runs on.
    """
    key = store_key()
    for stale in root.iterdir() if root.is_dir() else ():
        if stale.name == key:
            continue
        if stale.is_dir():
            shutil.rmtree(stale)
        else:
            stale.unlink()
    return get_cache(root / key)


def _run(execute: Execute, nb: nbformat.NotebookNode, cwd: Path) -> Executed | NotebookFailed:
    """The notebook run by ``execute`` and how long it took (s), or how it failed."""
    start = time.perf_counter()
    try:
        return execute(nb, cwd), time.perf_counter() - start
    except NotebookFailed as error:
        return error


def _in_parallel(execute: Execute, jobs: int, work: list[tuple[int, nbformat.NotebookNode, Path]]
                 ) -> Iterator[tuple[int, Executed | NotebookFailed]]:
    """Each ``(index, outcome)`` of ``work`` (index, notebook, cwd) as it ends, run in ``jobs`` processes.

    Processes, not threads: nbclient stops a kernel on Ctrl-C only from a main thread, so with
    threads Ctrl-C waited for the running notebooks to end. A fork server (safe in a process
    with threads, a test's browser say) forks each worker with the heavy modules imported,
    about 2 s a worker otherwise; not apbi_lite.book, which a worker under ``python -m
    apbi_lite.book`` imports as its __main__. Only ``jobs`` notebooks are handed out at a
    time: after Ctrl-C, none starts. One job runs here, with no worker to start.
    """
    if jobs == 1:
        yield from ((i, _run(execute, nb, cwd)) for i, nb, cwd in work)
        return
    context = multiprocessing.get_context("forkserver")
    context.set_forkserver_preload(["apbi_lite.book_cache", "nbclient"])
    queue = list(work)
    running: dict[Future[Executed | NotebookFailed], int] = {}
    with ProcessPoolExecutor(jobs, mp_context=context) as pool:
        while queue or running:
            while queue and len(running) < jobs:
                i, nb, cwd = queue.pop(0)
                running[pool.submit(_run, execute, nb, cwd)] = i
            future = next(as_completed(running))
            yield running.pop(future), future.result()


def cached_run(store: JupyterCacheBase, nb: nbformat.NotebookNode) -> nbformat.NotebookNode | None:
    """``nb`` with the outputs of the run ``store`` holds of it, or None if it holds none."""
    try:
        return store.merge_match_into_notebook(nb, nb_meta=CACHED_METADATA)[1]
    except KeyError:
        return None


def executed_notebooks(paths: list[Path], notebooks: list[nbformat.NotebookNode], execute: Execute,
                       store: JupyterCacheBase) -> list[nbformat.NotebookNode]:
    """Each notebook executed: from ``store`` if it matches, else run by ``execute`` and stored.

    The stale notebooks run at once, each in its own kernel, from one worker process per core
    (``execute`` must pickle). A failure does not stop the others: they finish and are stored,
    so the next build re-runs only what failed; then NotebookFailed names each failed notebook
    and its error. Prints one line per notebook and a summary.
    """
    label = [f"[{i + 1}/{len(paths)}] {p.name}" for i, p in enumerate(paths)]
    done: dict[int, nbformat.NotebookNode] = {}
    for i, nb in enumerate(notebooks):
        if (run := cached_run(store, nb)) is not None:
            done[i] = run
            print(f"{label[i]}  cached", flush=True)
    stale = [i for i in range(len(paths)) if i not in done]
    if not stale:
        print(f"{len(paths)} notebooks, all cached", flush=True)
        return [done[i] for i in range(len(paths))]
    jobs = min(os.cpu_count() or 1, len(stale))
    print(f"executing {len(stale)} of {len(paths)} notebooks, {jobs} at a time ...", flush=True)
    failures: list[str] = []
    start, busy = time.perf_counter(), 0.0
    for i, outcome in _in_parallel(execute, jobs, [(i, notebooks[i], paths[i].parent) for i in stale]):
        if isinstance(outcome, NotebookFailed):
            failures.append(f"{paths[i].name}: {outcome}")
            print(f"{label[i]}  FAILED: {outcome}", flush=True)
            continue
        nb, seconds = outcome
        # Not jupyter-cache's validity check: it rejects an empty code cell (nbclient skips it, so it keeps
        # no execution count); what is stored here has just run to its end.
        store.cache_notebook_bundle(CacheBundleIn(nb, str(paths[i])), check_validity=False, overwrite=True)
        # The page is made from the stored copy (its JSON keys sorted), as a warm build's will be.
        _, done[i] = store.merge_match_into_notebook(nb, nb_meta=CACHED_METADATA)
        busy += seconds
        print(f"{label[i]}  executed in {seconds:.1f} s", flush=True)
    print(f"{len(paths)} notebooks: {len(stale) - len(failures)} executed ({busy:.1f} s of run time in "
          f"{time.perf_counter() - start:.1f} s), {len(paths) - len(stale)} cached, {len(failures)} failed", flush=True)
    if failures:
        raise NotebookFailed(failures[0] if len(failures) == 1 else f"{len(failures)} notebooks failed: "
                             + "; ".join(failures))
    return [done[i] for i in range(len(paths))]
