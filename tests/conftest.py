"""Shared fixtures and helpers: one headless Chromium per test process for its browser
tests, one build of the book per test run for every test that reads it (and for nbval,
tests/nbval_book.py), a page opened offline, a free port on 127.0.0.1 and a wait for a
server started on it; and how the tests are sorted into tiers and onto the workers.

Playwright's sync API runs one event loop at a time, so a process's tests share a single
browser. Without chromium (Debian's package; ``.ci/run`` installs it) the browser tests
skip outside CI, saying so, and fail in CI (where ``CI`` is set).

The tiers are markers (pyproject.toml): ``browser`` (a test that uses the browser),
``notebook`` (it executes notebooks, or reads the book built from them), ``physics`` (a
MuJoCo simulation) and ``slow`` (an exact re-computation of a recorded reference); every
other test is ``quick`` (``make quick``). ``make test`` runs them all on one worker per
core (pytest-xdist, ``--dist loadgroup``): the tests that share a module's fixture, the
book or the JupyterLab server go to one worker together, so nothing is computed twice.
"""

import os
import re
import shutil
import socket
import subprocess
import time
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

import nbformat
import pytest
from filelock import FileLock
from hypothesis import settings

# One thread per process for BLAS, OpenMP and torch, before numpy is imported: the tests run
# one worker per core, each starting kernels and servers of its own, and BLAS threads that
# spin waiting for a core they share made tests several times slower.
for _threads in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(_threads, "1")

# In CI the property tests draw the same examples every run: a red build is then a
# regression, not a new random draw (locally they keep exploring).
settings.register_profile("ci", derandomize=True)
if os.environ.get("CI"):
    settings.load_profile("ci")

CHROMIUM = shutil.which("chromium") or "/usr/bin/chromium"
CHROMIUM_ARGS = ["--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run", "--disable-background-networking",
                 "--disable-component-update", "--disable-sync"]


@pytest.fixture(scope="session")
def browser():
    """A headless Chromium (playwright ``Browser``), closed at the end of the session."""
    if not os.path.exists(CHROMIUM):
        if os.environ.get("CI"):
            pytest.fail(f"chromium is missing at {CHROMIUM}; CI must install it (apt-get install chromium)")
        pytest.skip("no chromium on this machine (apt-get install chromium); the browser checks run in CI")
    from playwright.sync_api import sync_playwright

    with sync_playwright() as p:
        launched = p.chromium.launch(executable_path=CHROMIUM, args=CHROMIUM_ARGS)
        yield launched
        launched.close()


ROOT = Path(__file__).resolve().parents[1]
NOTEBOOKS = ROOT / "notebooks"
#: Where the tests build the book: where ``make book`` does, so that the two share the
#: book's cache of executed notebooks (apbi_lite.book_cache: keyed by the notebooks' code,
#: the package's source and the installed releases) and a notebook runs once for both.
BOOK = ROOT / "build" / "book"
#: Which test run built the book last (all workers of one run share the id).
BUILT_FOR = BOOK.parent / ".book-built-for"
_RUNS: dict[Path, nbformat.NotebookNode] = {}
#: How this process's build of the book ended: the book, or the error (a build is tried once).
_BUILT: list[Path | Exception] = []


def _run_id() -> str:
    return os.environ.get("PYTEST_XDIST_TESTRUNUID") or f"pid-{os.getpid()}"


def the_book() -> Path:
    """The book built from the notebooks as they are, once per test run whichever worker
    asks first (the others wait for it): the notebooks whose runs the cache does not hold
    execute, all at once. A failed build raises its NotebookFailed, here and at every later call."""
    from apbi_lite import book

    if not _BUILT:
        BOOK.parent.mkdir(parents=True, exist_ok=True)
        with FileLock(str(BOOK.parent / ".book.lock")):
            try:
                if not BOOK.exists() or not BUILT_FOR.exists() or BUILT_FOR.read_text() != _run_id():
                    BUILT_FOR.unlink(missing_ok=True)
                    book.build_book(NOTEBOOKS, BOOK)
                    BUILT_FOR.write_text(_run_id())
                _BUILT.append(BOOK)
            except book.NotebookFailed as error:
                _BUILT.append(error)
    if isinstance(_BUILT[0], Exception):
        raise _BUILT[0]
    return _BUILT[0]


def book_run(path: Path) -> nbformat.NotebookNode:
    """The notebook ``path`` (under notebooks/) as the book ran it: outputs, widget state.
    If the book's build failed, the notebooks that ran are still read from its cache, and
    only those that did not fail their tests, with the build's error."""
    from apbi_lite import book, book_cache

    path = Path(path)
    if path not in _RUNS:
        try:
            the_book()
            failure = None
        except book_cache.NotebookFailed as error:
            failure = error
        store = book_cache.open_store(book.cache_folder(BOOK))
        run = book_cache.cached_run(store, nbformat.read(path, as_version=4))
        if run is None:
            pytest.fail(f"the book's build did not run {path.name}: {failure}", pytrace=False)
        _RUNS[path] = run
    return _RUNS[path]


@pytest.fixture(scope="session")
def built_book():
    """The book (``the_book``), for every test that reads it (tests/test_book.py, tests/test_book_explorers.py)."""
    return the_book()


def until_parent_dies(command: list[str]) -> list[str]:
    """``command`` run so that it gets SIGTERM when the test process that starts it dies
    (util-linux's ``setpriv --pdeathsig``, where there is one): a test run that is killed
    (a crashed worker, a CI timeout) then leaves no server behind."""
    return ["setpriv", "--pdeathsig", "TERM", *command] if shutil.which("setpriv") else command


def free_port() -> int:
    """A port on 127.0.0.1 that nothing listens on (for a server a test starts)."""
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def wait_for_server(ready: Callable[[], object], process: subprocess.Popen, timeout_s: float = 60.0,
                    what: str = "the server") -> None:
    """Call ``ready()`` until it no longer raises OSError (a connection refused, an HTTP
    error): the server ``process`` started is up. Raises RuntimeError if the process
    exits or ``timeout_s`` passes first."""
    deadline = time.monotonic() + timeout_s
    while True:
        try:
            ready()
            return
        except OSError as error:
            if process.poll() is not None or time.monotonic() > deadline:
                raise RuntimeError(f"{what} did not start (exit code {process.poll()})") from error
            time.sleep(0.1)


@dataclass(frozen=True)
class OpenedPage:
    """What the book's tests read of a page opened offline (``open_offline``, its widget
    renderer run), as loaded."""

    problems: tuple[str, ...]  # refused requests, missing files, console and script errors
    images: tuple[bool, ...]  # each <img>: loaded and not empty
    widgets: int  # elements the widget renderer drew
    prose: str  # the text of the Markdown cells
    typeset: int  # MathJax's SVG formulas
    hrefs: tuple[str, ...]  # every link, resolved
    text: str  # the page's text
    explorer: bool  # whether it shows an explorer
    fonts: tuple[str, ...]  # an explorer label's font and the prose's (empty without an explorer)


def read_book_page(browser, path: Path) -> OpenedPage:
    """Open ``path`` offline, read it, close it (notebook 07's animated scene would
    otherwise go on drawing for the rest of the run)."""
    page, problems = open_offline(browser, path, settle_ms=1000)
    try:
        fonts = page.evaluate("""() => {
            const label = document.querySelector('.apbi-explorer label');
            const prose = document.querySelector('.jp-RenderedMarkdown p');
            return label && prose ? [getComputedStyle(label).fontFamily, getComputedStyle(prose).fontFamily] : [];
        }""")
        images = page.eval_on_selector_all("img", "els => els.map(e => e.complete && e.naturalWidth > 0)")
        return OpenedPage(
            tuple(problems), tuple(images),
            page.locator(".jupyter-widgets").count(),
            page.eval_on_selector_all(".jp-MarkdownOutput", "els => els.map(e => e.innerText).join(' ')"),
            page.locator("mjx-container svg").count(),
            tuple(page.eval_on_selector_all("a[href]", "els => els.map(e => e.href)")), page.inner_text("body"),
            page.locator(".apbi-explorer").count() > 0, tuple(fonts))
    finally:
        page.context.close()


@pytest.fixture(scope="session")
def book_pages(built_book, browser):
    """Every page of the book opened offline once and read, by file name (``OpenedPage``):
    the book's browser tests check these, instead of each opening every page again."""
    return {path.name: read_book_page(browser, path) for path in sorted(built_book.glob("*.html"))}


#: Every URL but a file's. A pattern, not a predicate: playwright matches a pattern in its
#: driver, while a predicate has every request (a page's scripts, fonts, figures) paused
#: and sent to this process to be asked about.
OFF_THIS_MACHINE_FILES = re.compile(r"^(?!file:)")


def open_offline(browser, path: Path, settle_ms: int = 0):
    """Open a page with every non-file request refused, typeset its math (MathJax, if it
    has it) and wait ``settle_ms`` more (for scripts that start after the load); the page,
    and a list that collects what goes wrong (refused requests, files that failed to
    load, console and script errors)."""
    context = browser.new_context()
    problems: list[str] = []
    context.route(OFF_THIS_MACHINE_FILES,
                  lambda route: (problems.append(f"network: {route.request.url}"), route.abort()))
    page = context.new_page()
    page.on("console", lambda m: m.type == "error" and problems.append(f"console: {m.text}"))
    page.on("pageerror", lambda e: problems.append(f"script error: {e}"))
    page.on("requestfailed", lambda r: r.url.startswith("file:") and problems.append(f"missing file: {r.url}"))
    page.goto(path.as_uri(), wait_until="load")
    page.evaluate("() => window.MathJax && MathJax.startup ? MathJax.startup.promise : null")
    if settle_ms:
        page.wait_for_timeout(settle_ms)
    return page, problems


#: The tiers a test can be in besides ``quick`` (pyproject.toml describes each).
TIERS = ("browser", "notebook", "physics", "slow")
#: Fixtures of session scope that the tests using them share on one worker (the group's name).
SESSION_GROUPS = {"built_book": "book", "book_pages": "book", "built_slides": "slides"}
#: Those of them that read the book, whose tests are in the ``notebook`` tier.
BOOK_FIXTURES = {"built_book", "book_pages"}


def pytest_collection_modifyitems(config, items):
    """Sort each test into its tier and its worker group.

    A test that uses the browser is ``browser``; nbval's cells and the tests that read the
    book are ``notebook`` and go to the ``book`` group (the book is built once per run in
    any case, but its readers then wait on one worker, not on two). A test that uses a
    fixture of module scope goes to its module's group, so that the fixture is made once.
    A test in none of the tiers is ``quick``.
    """
    from tests.nbval_book import BookRunCell

    for item in items:
        names = set(getattr(item, "fixturenames", ()))
        if "browser" in names:
            item.add_marker("browser")
        if names & BOOK_FIXTURES or isinstance(item, BookRunCell):
            item.add_marker("notebook")
        group = "book" if isinstance(item, BookRunCell) else next(
            (g for f, g in SESSION_GROUPS.items() if f in names), None)
        if group is None and hasattr(item, "_fixtureinfo"):
            defs = item._fixtureinfo.name2fixturedefs
            if any(d[-1].scope == "module" for d in defs.values() if d):
                group = item.module.__name__
        if group and not item.get_closest_marker("xdist_group"):
            item.add_marker(pytest.mark.xdist_group(group))
        if not any(item.get_closest_marker(t) for t in TIERS):
            item.add_marker("quick")


#: Set to a folder to have each test process write when each test ran there, a JSON line
#: per test (``python -m benchmarks tests`` reads them to time the suite's phases).
TIMES_ENV = "APBI_LITE_TEST_TIMES"


@pytest.hookimpl(hookwrapper=True)
def pytest_runtest_protocol(item, nextitem):
    folder = os.environ.get(TIMES_ENV)
    start = time.time()
    yield
    if folder:
        import json

        worker = os.environ.get("PYTEST_XDIST_WORKER", "main")
        line = {"test": item.nodeid, "worker": worker, "start": start, "end": time.time(),
                "tiers": sorted(t for t in (*TIERS, "quick") if item.get_closest_marker(t))}
        with open(Path(folder) / f"{worker}.jsonl", "a") as out:
            out.write(json.dumps(line) + "\n")
