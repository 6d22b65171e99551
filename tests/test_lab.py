"""The notebooks in a live kernel, as a student opens them: a JupyterLab server on
127.0.0.1 (a random free port, a token, no browser of its own), the student's copy of each
notebook (``make student``: the solutions removed) opened in Debian's chromium, every cell
run, no error output, every widget drawn as a control, one control of every explorer moved
until its figure changes, and every exercise's check saying it is not done yet. Every
process the test starts (the server, its kernels and what they start, such as notebook
07's meshcat server) is stopped at the end, even when a check fails.

The student's copy is every cell of the notebook but the solutions, which hold no explorer
(tests/test_student.py); the solutions run in the book's run of the full notebook, which
nbval checks (tests/nbval_book.py). So each notebook executes once here and once there.
The kernels run as for a committed notebook (``book.COMMITTED_ENV``): notebook 07 shows a
note in place of its 3-D page, whose animation, drawn in software, cost a tenth of this
test's time; tests/robot/test_scene.py plays that page in chromium.

The ``browser`` fixture (tests/conftest.py) needs chromium: without it this test skips
outside CI, saying so, and fails in CI. The notebooks run from a copy, so JupyterLab's
autosave never touches the committed files.
"""

from __future__ import annotations

import json
import os
import re
import secrets
import shutil
import signal
import subprocess
import sys
import tempfile
import time
import urllib.request
from functools import partial
from pathlib import Path

import nbformat
import psutil
import pytest
from playwright.sync_api import TimeoutError as PlaywrightTimeout

from apbi_lite.book import COMMITTED_ENV, notebook_paths, strip_solutions
from apbi_lite.widgets import METADATA_KEY
from tests.conftest import free_port, until_parent_dies

pytestmark = pytest.mark.notebook

ROOT = Path(__file__).resolve().parents[1]
PATHS = notebook_paths(ROOT / "notebooks")
#: The longest a notebook may take to run all its cells in the browser (s).
RUN_TIMEOUT_S = 300
#: The longest an explorer's figure may take to change after a control moved (s).
REDRAW_TIMEOUT_S = 30
WIDGET_VIEW = "application/vnd.jupyter.widget-view+json"
#: The notebooks that must show an explorer (08 has none).
EXPLORERS = {"01", "02", "03", "04", "05", "06", "07"}
#: An environment variable the server is started with, which every process it starts inherits.
MARKER = "APBI_LITE_LAB_TEST"
#: JupyterLab settings for the test: every cell in the DOM (no windowed rendering, so that
#: every output can be checked), and no news or update checks (no network).
SETTINGS = {
    "@jupyterlab/notebook-extension/tracker.jupyterlab-settings": {"windowingMode": "none"},
    "@jupyterlab/apputils-extension/notification.jupyterlab-settings": {"fetchNews": "false",
                                                                         "checkForUpdates": False},
}


class Lab:
    """A running JupyterLab server: its address, token, and every process it has started."""

    def __init__(self, process: subprocess.Popen, port: int, token: str, folder: Path):
        self.process, self.port, self.token, self.folder = process, port, token, folder
        self.seen: dict[int, psutil.Process] = {}

    @property
    def url(self) -> str:
        return f"http://127.0.0.1:{self.port}"

    def api(self, method: str, path: str) -> object:
        request = urllib.request.Request(f"{self.url}/api/{path}", method=method,
                                         headers={"Authorization": f"token {self.token}"})
        with urllib.request.urlopen(request, timeout=10) as reply:
            body = reply.read()
        return json.loads(body) if body else None

    def record(self) -> list[psutil.Process]:
        """Note every process the server started, now: its descendants (kernels start
        sessions of their own, so a process group alone would miss them) and any process
        that carries the server's environment marker (one that left the tree by
        daemonising); return those alive, the server itself left out."""
        try:
            for child in psutil.Process(self.process.pid).children(recursive=True):
                self.seen.setdefault(child.pid, child)
        except psutil.NoSuchProcess:
            pass
        for proc in psutil.process_iter():
            try:
                if proc.pid != self.process.pid and proc.environ().get(MARKER) == self.token:
                    self.seen.setdefault(proc.pid, proc)
            except (psutil.NoSuchProcess, psutil.AccessDenied, psutil.ZombieProcess):
                pass

        def alive(proc: psutil.Process) -> bool:
            try:
                return proc.is_running() and proc.status() != psutil.STATUS_ZOMBIE
            except psutil.NoSuchProcess:
                return False

        return [p for p in self.seen.values() if alive(p)]

    def shut_down_kernels(self) -> None:
        self.record()
        for session in self.api("GET", "sessions"):  # type: ignore[union-attr]
            self.api("DELETE", f"sessions/{session['id']}")

    def stop(self) -> None:
        """Stop the server and everything it started: kernels via the API, then SIGTERM to
        the server's group, then SIGKILL to whatever is left, groups included."""
        self.record()
        try:
            self.shut_down_kernels()
        except OSError:
            pass
        self.record()
        if self.process.poll() is None:
            os.killpg(self.process.pid, signal.SIGTERM)
            try:
                self.process.wait(timeout=15)
            except subprocess.TimeoutExpired:
                pass
        for proc in [psutil.Process(self.process.pid)] if self.process.poll() is None else []:
            proc.kill()
        for proc in self.seen.values():
            try:
                os.killpg(proc.pid, signal.SIGKILL) if os.getpgid(proc.pid) == proc.pid else proc.kill()
            except (ProcessLookupError, psutil.NoSuchProcess):
                pass
        self.process.wait(timeout=15)
        psutil.wait_procs(list(self.seen.values()), timeout=10)


@pytest.fixture(scope="module")
def lab(tmp_path_factory, browser):
    """A JupyterLab server on the student's copies of the notebooks, stopped (with all it started) at the end."""
    home = tmp_path_factory.mktemp("lab")
    folder = home / "notebooks"
    folder.mkdir()
    for path in PATHS:
        nbformat.write(strip_solutions(nbformat.read(path, as_version=4)), folder / path.name)
    settings = home / "settings"
    for name, value in SETTINGS.items():
        target = settings / name
        target.parent.mkdir(parents=True, exist_ok=True)
        target.write_text(json.dumps(value))
    port, token = free_port(), secrets.token_hex(16)
    # Its kernels listen on Unix sockets, as the book's do (apbi_lite.book.kernel_config), in
    # a folder short enough for a socket's path (at most 107 bytes) under any pytest basetemp.
    runtime = Path(tempfile.mkdtemp(prefix="lab-"))
    env = {**os.environ, **COMMITTED_ENV, "JUPYTERLAB_SETTINGS_DIR": str(settings),
           "JUPYTERLAB_WORKSPACES_DIR": str(home / "ws"), "JUPYTER_RUNTIME_DIR": str(runtime),
           "PYTHONPATH": str(ROOT), MARKER: token}
    command = [sys.executable, "-m", "jupyter", "lab", "--no-browser", "--ip=127.0.0.1", f"--port={port}",
               "--ServerApp.port_retries=0", f"--IdentityProvider.token={token}", f"--ServerApp.root_dir={folder}",
               "--KernelManager.transport=ipc", "--LabApp.expose_app_in_browser=True", "--LabApp.news_url=",
               "--LabApp.check_for_updates_class=jupyterlab.NeverCheckForUpdate"]
    if os.geteuid() == 0:
        command.append("--allow-root")
    log = open(home / "server.log", "wb")
    process = subprocess.Popen(until_parent_dies(command), cwd=folder, env=env, stdout=log, stderr=subprocess.STDOUT,
                               start_new_session=True)
    server = Lab(process, port, token, folder)
    try:
        deadline = time.monotonic() + 60
        while True:
            try:
                server.api("GET", "status")
                break
            except OSError as error:
                if process.poll() is not None or time.monotonic() > deadline:
                    log_text = (home / "server.log").read_text()[-2000:]
                    raise RuntimeError(f"JupyterLab did not start: {log_text}") from error
                time.sleep(0.3)
        yield server
    finally:
        server.stop()
        log.close()
        shutil.rmtree(runtime, ignore_errors=True)


#: Where the page may load from: this machine (the lab's server, and a kernel's own servers
#: such as notebook 07's meshcat viewer, which listen on 127.0.0.1 at ports of their own).
LOCAL = "http://127.0.0.1:"
#: Every URL but those: a pattern, matched in playwright's driver (a predicate would have
#: every request of the lab, its scripts and its API calls, sent here to be asked about).
OFF_THIS_MACHINE = re.compile(rf"^(?!{re.escape(LOCAL)})")


class LabPage:
    """One browser tab on the lab, JupyterLab loaded once for every notebook the tests open
    in it (loading the app anew took a few seconds a notebook); requests off this machine
    are refused and recorded in ``problems``, with script errors."""

    def __init__(self, browser, lab: Lab):
        self.context = browser.new_context(viewport={"width": 1400, "height": 1000})
        self.problems: list[str] = []
        self.context.route(OFF_THIS_MACHINE,
                           lambda route: (self.problems.append(f"network: {route.request.url}"), route.abort()))
        self.page = self.context.new_page()
        self.page.on("pageerror", lambda e: self.problems.append(f"script error: {e}"))
        self.page.goto(f"{lab.url}/lab?reset&token={lab.token}")
        self.page.wait_for_function("() => window.jupyterapp && jupyterapp.started", timeout=60_000)

    def open(self, name: str):
        """Open ``name`` (the only notebook open), once its kernel is idle; the page, and
        the list of what goes wrong from now on."""
        self.problems.clear()
        self.close_notebooks()
        # the command's value, the notebook's widget, is left in the page: returned, playwright
        # would serialise its whole object graph (megabytes) to Python
        self.page.evaluate("async (name) => { await jupyterapp.commands.execute('docmanager:open', {path: name}); }",
                           name)
        self.page.wait_for_function("""(name) => {
          const w = jupyterapp.shell.currentWidget;
          return w && w.context && w.context.path === name && w.sessionContext && w.sessionContext.session
                 && w.sessionContext.session.kernel && w.sessionContext.session.kernel.status === 'idle';
        }""", arg=name, timeout=60_000)
        return self.page, self.problems

    def close_notebooks(self) -> None:
        """Close every open notebook, its changes dropped (closing one with unsaved outputs would ask)."""
        self.page.evaluate("""() => { for (const w of Array.from(jupyterapp.shell.widgets('main'))) {
          if (w.context) { w.context.model.dirty = false; w.close(); } } }""")
        self.page.wait_for_function("() => !Array.from(jupyterapp.shell.widgets('main')).some(w => w.context)")

    def close(self) -> None:
        self.context.close()


@pytest.fixture(scope="module")
def lab_page(lab, browser):
    page = LabPage(browser, lab)
    yield page
    page.close()


#: The notebook's cells as JupyterLab's model holds them: execution count, errors, widget views.
CELLS_JS = """() => {
  const nb = jupyterapp.shell.currentWidget.content;
  return Array.from(nb.model.cells).map((cell, i) => {
    const outputs = cell.type === 'code' ? cell.toJSON().outputs : [];
    const text = o => [].concat(o.text || (o.data && o.data['text/plain']) || '').join('');
    return {i, type: cell.type, count: cell.type === 'code' ? cell.executionCount : null,
            source: cell.sharedModel.getSource().slice(0, 80), text: outputs.map(text).join(''),
            errors: outputs.filter(o => o.output_type === 'error').map(o => o.ename + ': ' + o.evalue),
            views: outputs.filter(o => o.data && o.data['""" + WIDGET_VIEW + """']).length};
  });
}"""


def clear_all(page) -> None:
    """Clear the committed outputs (the run starts from a notebook with none)."""
    page.evaluate("() => jupyterapp.commands.execute('notebook:clear-all-cell-outputs')")
    page.wait_for_function("() => Array.from(jupyterapp.shell.currentWidget.content.model.cells)"
                           ".every(c => c.type !== 'code' || c.executionCount === null)")


def run_cells(page, start: int, end: int, timeout_s: float = RUN_TIMEOUT_S) -> list[dict]:
    """Run cells ``start`` to ``end - 1`` (selected, then Run > Run Selected Cells) and wait
    until the kernel is idle with each of their code cells executed or an error has
    stopped the run; the notebook's cells (CELLS_JS) then."""
    page.evaluate("""([start, end]) => {
      const nb = jupyterapp.shell.currentWidget.content;
      nb.deselectAll();
      nb.activeCellIndex = start;
      nb.extendContiguousSelectionTo(end - 1);
      return jupyterapp.commands.execute('notebook:run-cell');
    }""", [start, end])
    page.wait_for_function("""([start, end]) => {
      const w = jupyterapp.shell.currentWidget;
      const cells = Array.from(w.content.model.cells).slice(start, end).filter(c => c.type === 'code');
      const busy = w.sessionContext.session.kernel.status !== 'idle';
      const pending = w.content.widgets.some(c => c.model.type === 'code' && c.promptNode
                                                 && c.promptNode.textContent.includes('*'));
      // read from the output models: a cell's toJSON() would copy its figures every poll
      const failed = cells.some(c => Array.from({length: c.outputs.length}, (_, k) => c.outputs.get(k).type)
                                           .includes('error'));
      return !busy && !pending && (failed || cells.every(c => c.executionCount !== null));
    }""", arg=[start, end], timeout=timeout_s * 1000, polling=100)
    return page.evaluate(CELLS_JS)


def run_all(page) -> list[dict]:
    """Clear the committed outputs and run every cell on the fresh kernel."""
    clear_all(page)
    return run_cells(page, 0, page.evaluate("() => jupyterapp.shell.currentWidget.content.model.cells.length"))


def student_cells(path: Path) -> list[nbformat.NotebookNode]:
    """The committed notebook's cells, outputs kept, that its student's copy keeps (in its order)."""
    kept = {c.id for c in strip_solutions(nbformat.read(path, as_version=4)).cells}
    return [c for c in nbformat.read(path, as_version=4).cells if c.id in kept]


def explorer_cells(path: Path) -> list[int]:
    """The cells of the student's copy whose outputs in the committed notebook are an
    explorer's (marked in the output's metadata, see apbi_lite.widgets)."""
    return [i for i, c in enumerate(student_cells(path)) if c.cell_type == "code"
            and any(METADATA_KEY in o.get("metadata", {}) for o in c.outputs)]


def check_cells(path: Path) -> list[int]:
    """The cells of the student's copy that run an exercise's check (apbi_lite.exercises)."""
    return [i for i, c in enumerate(student_cells(path)) if c.cell_type == "code" and "exercises.check" in c.source]


#: For each cell index given: its output area's widget views drawn as controls (a top-level
#: output whose content is a widget), the error texts it shows, and its sliders and dropdowns.
WIDGETS_JS = """(cells) => cells.map(i => {
  const area = jupyterapp.shell.currentWidget.content.widgets[i].node.querySelector('.jp-Cell-outputArea');
  const outputs = Array.from(area.querySelectorAll(':scope > .jp-OutputArea-child > .jp-OutputArea-output'));
  return {i,
    drawn: outputs.filter(o => o.firstElementChild && o.firstElementChild.classList.contains('jupyter-widgets')).length,
    broken: Array.from(area.querySelectorAll('.jp-OutputArea-output')).map(o => o.innerText)
             .filter(t => t.includes('Error displaying widget')),
    sliders: area.querySelectorAll('.widget-slider .noUi-handle, .widget-hslider .noUi-handle').length,
    dropdowns: area.querySelectorAll('.widget-dropdown select').length,
    toggles: area.querySelectorAll('.widget-toggle-buttons button, .widget-checkbox input').length,
    figure: area.querySelectorAll('img, canvas').length > 0};
})"""

#: What an explorer shows, as a short string that changes when it redraws: its images and
#: canvases, else its text: the outputs with no controls, and in an output with controls
#: its HTML widgets' text (notebook 07's status line: its 3-D view is meshcat's, in an
#: iframe of another origin), the controls' labels and readouts left out. The kind, then
#: the content's length and a 53-bit hash of it (cyrb53): the content itself, images as
#: data URLs, ran to megabytes a call, and carrying them to Python and back cost more
#: than the rest of the test's own work.
FIGURE_JS = """(i) => {
  const hash = (s) => {
    let h1 = 0xdeadbeef, h2 = 0x41c6ce57;
    for (let k = 0; k < s.length; k++) {
      const c = s.charCodeAt(k);
      h1 = Math.imul(h1 ^ c, 2654435761); h2 = Math.imul(h2 ^ c, 1597334677);
    }
    h1 = Math.imul(h1 ^ (h1 >>> 16), 2246822507) ^ Math.imul(h2 ^ (h2 >>> 13), 3266489909);
    h2 = Math.imul(h2 ^ (h2 >>> 16), 2246822507) ^ Math.imul(h1 ^ (h1 >>> 13), 3266489909);
    return s.length + '/' + (4294967296 * (2097151 & h2) + (h1 >>> 0));
  };
  const node = jupyterapp.shell.currentWidget.content.widgets[i].node;
  const area = node.querySelector('.jp-Cell-outputArea');
  const drawn = c => { try { return c.toDataURL(); } catch (e) { return ''; } };
  const pictures = Array.from(area.querySelectorAll('img')).map(e => e.src)
    .concat(Array.from(area.querySelectorAll('canvas')).map(drawn));
  if (pictures.length) return 'figure:' + hash(pictures.join('|'));
  const text = Array.from(area.querySelectorAll('.jp-OutputArea-output'))
    .map(o => o.querySelector('.widget-slider, .widget-hslider, .widget-dropdown')
      ? Array.from(o.querySelectorAll('.widget-html-content')).map(h => h.innerText).join('\\n')
      : o.innerText).join('\\n');
  return 'text:' + hash(text);
}"""


def move_slider(page, cell: int, k: int) -> None:
    """Drag the k-th slider handle of the cell's outputs a tenth of its track to the left
    (to the right when it is near the left end), and release it there, as a person would;
    if its readout still shows the same value (a slider of few steps snaps back), drag it
    further, up to half its track. Leftwards, the lower handle of a range widens the
    interval, which keeps it valid."""
    handle = page.locator(".jp-Notebook .jp-Cell").nth(cell).locator(
        ".widget-slider .noUi-handle, .widget-hslider .noUi-handle").nth(k)
    track = handle.locator("xpath=ancestor::*[contains(@class, 'noUi-target')][1]")
    readout = handle.locator("xpath=ancestor::*[contains(@class, 'widget-slider') or "
                             "contains(@class, 'widget-hslider')][1]").locator(".widget-readout").first
    handle.scroll_into_view_if_needed()
    shown = readout.inner_text()
    direction = 0.0
    for tenths in range(1, 6):
        box, bar = handle.bounding_box(), track.bounding_box()
        assert box and bar
        x, y = box["x"] + box["width"] / 2, box["y"] + box["height"] / 2
        direction = direction or (-1.0 if x - bar["width"] / 10 > bar["x"] else 1.0)
        step = direction * tenths * bar["width"] / 10
        page.mouse.move(x, y)
        page.mouse.down()
        page.mouse.move(x + step / 2, y, steps=4)
        page.mouse.move(x + step, y, steps=4)
        page.mouse.up()
        page.wait_for_timeout(200)
        if readout.inner_text() != shown:
            return


def choose_another(page, cell: int, k: int) -> None:
    select = page.locator(".jp-Notebook .jp-Cell").nth(cell).locator(".widget-dropdown select").nth(k)
    select.scroll_into_view_if_needed()
    options = select.locator("option").all_inner_texts()
    current = select.evaluate("s => s.selectedIndex")
    select.select_option(index=(current + 1) % len(options))


def toggle(page, cell: int, k: int) -> None:
    """Click the k-th toggle button or checkbox of the cell's outputs (the first not pressed)."""
    controls = page.locator(".jp-Notebook .jp-Cell").nth(cell).locator(
        ".widget-toggle-buttons button:not(.mod-active), .widget-checkbox input")
    controls.nth(k).scroll_into_view_if_needed()
    controls.nth(k).click()


def redraws(page, cell: int, move) -> float:
    """Move a control with ``move`` and wait until the explorer's figure changes (a figure
    for a figure: a message in its place does not count); the seconds it took in the browser."""
    before = page.evaluate(FIGURE_JS, cell)
    start = time.perf_counter()
    move()
    page.wait_for_function(f"""(before) => {{
      const now = ({FIGURE_JS})({cell});
      return now !== before && (!before.startsWith('figure:') || now.startsWith('figure:'));
    }}""", arg=before, timeout=REDRAW_TIMEOUT_S * 1000, polling=100)
    return time.perf_counter() - start


def moves_of(page, w: dict) -> list:
    """The moves to try on a cell's widgets (WIDGETS_JS): its first slider and its first
    dropdown, else its first toggle."""
    moves = ([partial(move_slider, page, w["i"], 0)] if w["sliders"] else []) + \
            ([partial(choose_another, page, w["i"], 0)] if w["dropdowns"] else [])
    return moves or ([partial(toggle, page, w["i"], 0)] if w["toggles"] else [])


@pytest.mark.parametrize("path", PATHS, ids=[p.stem for p in PATHS])
def test_the_students_copy_runs_in_jupyterlab_its_explorers_redraw_and_its_checks_say_not_done(lab, lab_page, path):
    """As a student does: run the cells down to each explorer, move its controls, run on;
    once every cell has run (as after Run All Cells), each explorer still redraws; every
    exercise's check, run on its stub, says so."""
    explorers = explorer_cells(path)
    if path.name[:2] in EXPLORERS:
        assert explorers, f"{path.name}: the committed notebook shows no explorer"
    page, problems = lab_page.open(path.name)
    try:
        clear_all(page)
        total = page.evaluate("() => jupyterapp.shell.currentWidget.content.model.cells.length")
        ran, timings, drawn = 0.0, [], 0
        for start, end in zip([0] + [e + 1 for e in explorers], [e + 1 for e in explorers] + [total]):
            if start == end:
                continue
            began = time.perf_counter()
            cells = run_cells(page, start, end)
            ran += time.perf_counter() - began
            errors = [f"cell {c['i'] + 1}: {e}" for c in cells for e in c["errors"]]
            assert errors == [], f"{path.name}: {errors}"
            views = {c["i"]: c["views"] for c in cells[start:end] if c["views"]}
            widgets = page.evaluate(WIDGETS_JS, list(views))
            for w in widgets:
                assert w["broken"] == [], f"{path.name}, cell {w['i'] + 1}: {w['broken']}"
                assert w["drawn"] == views[w["i"]], \
                    f"{path.name}, cell {w['i'] + 1}: a widget is not drawn as a control"
            drawn += sum(w["drawn"] for w in widgets)
            for w in widgets:
                moves = moves_of(page, w)
                assert moves or not w["figure"], f"{path.name}, cell {w['i'] + 1}: an explorer with no control to move"
                if w["i"] in explorers:
                    assert moves, f"{path.name}, cell {w['i'] + 1}: an explorer with no control to move"
                timings += [redraws(page, w["i"], move) for move in moves]
            if end - 1 in explorers:
                assert end - 1 in views, f"{path.name}, cell {end}: its explorer is not drawn as a widget"
        assert all(c["count"] is not None for c in cells if c["type"] == "code"), f"{path.name}: not every cell ran"
        if path.name[:2] in EXPLORERS:
            assert drawn >= 1 and len(timings) >= 1, f"{path.name}: no explorer drawn, or none of its controls moved"
        after = page.evaluate(CELLS_JS)
        errors = [f"cell {c['i'] + 1}: {e}" for c in after for e in c["errors"]]
        assert errors == [], f"{path.name}: after moving the controls: {errors}"
        for i in explorers:  # no later cell has closed it
            (w,) = page.evaluate(WIDGETS_JS, [i])
            timings.append(redraws(page, i, moves_of(page, w)[0]))
        for i in check_cells(path):
            assert "not done yet" in after[i]["text"], f"{path.name}, cell {i + 1}: {after[i]['text']!r}"
        assert problems == [], f"{path.name}: {problems}"
        print(f"\n{path.name}: ran in {ran:.1f} s; {drawn} widget views drawn; "
              f"{len(timings)} controls moved, redraws {', '.join(f'{t:.2f}' for t in timings) or 'none'} s",
              file=sys.stderr)
    finally:
        lab_page.close_notebooks()
        lab.shut_down_kernels()
    alive = lab.record()
    deadline = time.monotonic() + 20
    while alive and time.monotonic() < deadline:
        time.sleep(0.5)
        alive = lab.record()
    assert alive == [], f"{path.name}: still running after its kernel was shut down: " \
                        f"{[' '.join(p.cmdline())[:120] for p in alive]}"


def test_the_lab_page_refuses_and_names_every_request_off_this_machine(lab_page):
    lab_page.problems.clear()
    lab_page.page.evaluate("() => fetch('https://example.invalid/x.js').catch(() => null)")
    lab_page.page.evaluate("() => fetch('/api/status').then(r => r.status)")  # the lab's own server: allowed
    assert lab_page.problems == ["network: https://example.invalid/x.js"]


def test_make_lab_binds_this_machine_only_and_allows_root_only_as_root():
    shown = subprocess.run(["make", "-n", "lab", "lab-student"], cwd=ROOT,
                           capture_output=True, text=True, check=True).stdout
    labs = [line for line in shown.splitlines() if "jupyter lab" in line]
    assert [line.split()[-1] for line in labs] == ["notebooks", "build/student"], shown
    assert all("--ip=127.0.0.1" in line for line in labs)
    assert all(("--allow-root" in line) == (os.geteuid() == 0) for line in labs)


def test_the_checks_see_a_failing_cell_and_a_figure_that_does_not_redraw(lab, lab_page, monkeypatch):
    """The test's own machinery on a notebook made to fail: one explorer redraws, one keeps
    its figure whatever the slider says, and a cell raises, so that the one after it never
    runs (the run is over at the error, not at the timeout)."""
    monkeypatch.setattr(sys.modules[__name__], "REDRAW_TIMEOUT_S", 5)
    explorer = """import ipywidgets as widgets
import matplotlib.pyplot as plt
from IPython.display import display

def explorer(follows):
    slider, out = widgets.IntSlider(5, 0, 10, continuous_update=False), widgets.Output()
    def draw(change=None):
        with out:
            out.clear_output(wait=True)
            fig, ax = plt.subplots(figsize=(3, 2))
            ax.plot([0, 1], [0, slider.value if follows else 5])
            plt.show()
    slider.observe(draw, "value")
    draw()
    display(widgets.VBox([slider, out]))"""
    cells = [nbformat.v4.new_code_cell(explorer), nbformat.v4.new_code_cell("explorer(True)"),
             nbformat.v4.new_code_cell("explorer(False)"), nbformat.v4.new_code_cell("1 / 0"),
             nbformat.v4.new_code_cell("'never run'")]
    kernel = {"kernelspec": {"name": "python3", "display_name": "Python 3", "language": "python"}}
    nbformat.write(nbformat.v4.new_notebook(cells=cells, metadata=kernel), lab.folder / "zz_made_to_fail.ipynb")
    page, _ = lab_page.open("zz_made_to_fail.ipynb")
    try:
        ran = run_all(page)  # over at the error: else it would wait out RUN_TIMEOUT_S and fail
        assert [e for c in ran for e in c["errors"]] == ["ZeroDivisionError: division by zero"]
        assert ran[-1]["count"] is None
        drawn = page.evaluate(WIDGETS_JS, [1, 2])
        assert [(w["drawn"], w["sliders"], w["figure"], w["broken"]) for w in drawn] == [(1, 1, True, [])] * 2
        assert redraws(page, 1, partial(move_slider, page, 1, 0)) < REDRAW_TIMEOUT_S
        with pytest.raises(PlaywrightTimeout):
            redraws(page, 2, partial(move_slider, page, 2, 0))
    finally:
        lab_page.close_notebooks()
        lab.shut_down_kernels()


def test_a_server_started_until_its_parent_dies_dies_when_the_test_process_is_killed():
    """The lab's server is started so (conftest.until_parent_dies): a killed test run leaves none behind."""
    if not shutil.which("setpriv"):
        pytest.skip("no setpriv here (util-linux): the servers outlive a killed test run")
    starter = ("import subprocess, sys, time\n"
               f"server = subprocess.Popen({until_parent_dies(['sleep', '60'])!r}, start_new_session=True)\n"
               "print(server.pid, flush=True)\ntime.sleep(60)\n")
    parent = subprocess.Popen([sys.executable, "-c", starter], stdout=subprocess.PIPE, text=True)
    assert parent.stdout is not None
    server = psutil.Process(int(parent.stdout.readline()))
    try:
        # setpriv sets the death signal, then becomes the server: a parent killed before
        # that (a loaded machine may not have run setpriv yet) cannot signal it
        deadline = time.monotonic() + 30
        while server.cmdline()[:1] != ["sleep"] and time.monotonic() < deadline:
            time.sleep(0.05)
        parent.kill()
        parent.wait(timeout=10)
        psutil.wait_procs([server], timeout=10)
        assert not server.is_running() or server.status() == psutil.STATUS_ZOMBIE
    finally:
        if server.is_running():
            server.kill()
