"""The notebooks as a runnable suite and a static book.

``python -m apbi_lite.book execute notebooks``  re-execute in place (``make notebooks``)
``python -m apbi_lite.book student notebooks build/student``  copies without solutions
``python -m apbi_lite.book build notebooks build/book``  the static HTML book (``make book``;
executed notebooks are cached in build/.jupyter-cache, see book_cache)

Committed notebooks keep their outputs (what a reader sees on a code host, what nbval
compares) but no widget state: that is saved only into the book's pages.
"""

from __future__ import annotations

import argparse
import atexit
import html
import json
import logging
import os
import re
import shutil
import sys
import tempfile
import time
from collections.abc import Callable
from dataclasses import dataclass
from functools import partial
from pathlib import Path
from queue import Empty
from typing import Any

import nbformat

from apbi_lite.book_cache import NotebookFailed, executed_notebooks, open_store
from apbi_lite.guide import GUIDE_HREF, guide_page
from apbi_lite.widgets import GRID_ENV, METADATA_KEY, WIDGET_VIEW

#: The Jupyter kernel the notebooks run in (make installs it into .venv).
KERNEL = "python3"
TIMEOUT_S = 300
#: The longest single wait on a kernel's shell channel (see poll_in_slices).
SHELL_POLL_S = 1.0
#: What a kernel sees when it executes a notebook to be committed: notebook 07 then leaves
#: its 1.3 MB 3-D scene out (the book's pages keep it).
COMMITTED_ENV = {"APBI_LITE_INLINE_SCENE": "0"}
#: What a kernel sees when it executes a notebook for the book: explorers draw their grid
#: of figures (see apbi_lite.widgets).
BOOK_ENV = {GRID_ENV: "1"}
#: What an explorer's output keeps in a committed notebook (a code host and JupyterLab
#: before a run show its first figure) and in the book (its static HTML, see widgets).
COMMITTED_EXPLORER = ("image/png", "text/plain")
BOOK_EXPLORER = ("text/html", "text/plain")
#: The book's page template (JupyterLab's export plus navigation), shipped as package data.
TEMPLATE_DIR = Path(__file__).parent / "data" / "book_template"
#: Where ``npm ci --prefix book-assets`` puts MathJax, the widget renderer and require.js.
JS_MODULES = Path(__file__).resolve().parents[1] / "book-assets" / "node_modules"
#: The script URLs a page uses, all inside the book's own static/ folder.
MATHJAX_URL = "static/mathjax/tex-svg.js"
REQUIRE_JS_URL = "static/require.js"
WIDGET_RENDERER_URL = "static/html-manager/embed-amd.js"


@dataclass(frozen=True)
class Chapter:
    """A notebook's place in the book: its file, its page, title and one-line summary."""

    path: Path
    title: str
    summary: str

    @property
    def href(self) -> str:
        return self.path.with_suffix(".html").name

    @classmethod
    def of(cls, path: Path, nb: nbformat.NotebookNode) -> Chapter:
        """Title and summary from the first cell: ``# NN · Title`` and an ``*italic*`` line."""
        first = next((c.source for c in nb.cells if c.cell_type == "markdown"), "")
        title = next((line[2:].strip() for line in first.splitlines() if line.startswith("# ")), path.stem)
        italic = (re.fullmatch(r"\*([^*].*)\*", line.strip()) for line in first.splitlines())
        summary = next((m.group(1) for m in italic if m), "")
        return cls(path, title, summary)


def notebook_paths(folder: str | Path) -> list[Path]:
    """The suite's notebooks, in order (their names start with a two-digit number)."""
    paths = sorted(p for p in Path(folder).glob("[0-9][0-9]_*.ipynb"))
    if not paths:
        raise SystemExit(f"book: no notebooks (NN_name.ipynb) in {folder}")
    return paths


def poll_in_slices(channel: Any) -> None:
    """Make ``channel.get_msg(timeout)`` wait in polls of at most SHELL_POLL_S seconds.

    nbclient awaits a cell's reply in one poll of the shell socket, as long as the cell's
    timeout, while its Output-widget mimic sends on that socket; the poll then sometimes
    misses the reply until the timeout (nbclient issue 312: 6 of 70 runs of a notebook with
    an Output widget took the full timeout, 0 of 140 with this). A new poll sees it at once.
    """
    get_msg = channel.get_msg

    async def sliced(timeout: float | None = None) -> dict[str, Any]:
        deadline = None if timeout is None else time.monotonic() + timeout
        while True:
            left = SHELL_POLL_S if deadline is None else max(0.0, min(SHELL_POLL_S, deadline - time.monotonic()))
            try:
                return await get_msg(timeout=left)
            except Empty:
                if deadline is not None and time.monotonic() >= deadline:
                    raise

    channel.get_msg = sliced


#: nbclient's logger: silent, because execute reports its failures itself.
QUIET = logging.getLogger("apbi_lite.book.nbclient")
QUIET.addHandler(logging.NullHandler())
QUIET.propagate = False


def kernel_config(sockets: Path) -> Any:
    """A kernel that listens on Unix sockets inside ``sockets`` rather than on TCP ports:
    jupyter_client picks a TCP port by binding it and letting it go, and another process
    (a second kernel, a meshcat server) can take it before the kernel binds it, which
    kills the kernel at start-up ("Address already in use")."""
    from traitlets.config import Config

    return Config({"KernelManager": {"transport": "ipc", "ip": str(sockets / "kernel"),
                                     "connection_file": str(sockets / "kernel.json")}})


def kernel_error(stderr: str) -> str:
    """The error a kernel printed as it died: the last ``SomeError: ...`` line, else its last line."""
    lines = stderr.strip().splitlines()
    errors = [line for line in lines if re.match(r"[\w.]+(Error|Exception): ", line)]
    return (errors or lines or [""])[-1]


def execute(nb: nbformat.NotebookNode, cwd: Path, store_widget_state: bool = False,
            env: dict[str, str] | None = None) -> nbformat.NotebookNode:
    """Run every cell in a fresh kernel (its environment ours, updated with ``env``); a
    failing cell raises NotebookFailed, naming the cell and its error in one line."""
    from nbclient import NotebookClient
    from nbclient.exceptions import CellExecutionError, CellTimeoutError, DeadKernelError

    running = 0  # the index of the cell being run, for the message if it fails

    def on_cell_start(cell_index: int, **_: object) -> None:
        nonlocal running
        running = cell_index

    def on_notebook_start(**_: object) -> None:
        assert client.kc is not None
        poll_in_slices(client.kc.shell_channel)

    with tempfile.TemporaryDirectory(prefix="apbi-kernel-") as sockets:
        # nbclient always records widget state: its Output-widget mimic writes what an
        # Output widget captures (an explorer's figure) into that state and raises KeyError
        # when it is off. The state is dropped below when it is not wanted.
        client = NotebookClient(nb, timeout=TIMEOUT_S, kernel_name=KERNEL,
                                resources={"metadata": {"path": str(cwd)}}, config=kernel_config(Path(sockets)),
                                store_widget_state=True, record_timing=False, on_cell_start=on_cell_start,
                                on_notebook_start=on_notebook_start,
                                extra_arguments=["--IPKernelApp.log_level=ERROR"],  # no start-up chatter
                                log=QUIET)  # its one error, the kernel's death, is ours to report
        stderr_path = Path(sockets) / "stderr.txt"  # the kernel's own start-up errors, for the message
        try:
            with stderr_path.open("w") as stderr:
                client.execute(env={**os.environ, **(env or {})}, stderr=stderr)
        except (CellExecutionError, CellTimeoutError, DeadKernelError) as error:
            if isinstance(error, CellExecutionError):
                what = ": ".join(filter(None, (error.ename, error.evalue)))
            else:
                what = str(error)
            raise NotebookFailed(f"cell {running + 1}: {what.strip().splitlines()[0]}") from error
        except RuntimeError as error:
            if "kernel_info" not in str(error):  # not jupyter_client's "Kernel died before replying to kernel_info"
                raise
            # nbclient has shut the kernel down already, but leaves its exit hook to do it again
            atexit.unregister(client._cleanup_kernel)
            raise NotebookFailed(f"the kernel did not start: {kernel_error(stderr_path.read_text()) or error}"
                                 ) from error
    if not store_widget_state:
        nb.metadata.pop("widgets", None)
    return nb


def strip_solutions(nb: nbformat.NotebookNode) -> nbformat.NotebookNode:
    """The student's copy: cells tagged ``solution`` removed, every output cleared."""
    nb.cells = [c for c in nb.cells if "solution" not in c.get("metadata", {}).get("tags", [])]
    for cell in nb.cells:
        if cell.cell_type == "code":
            cell.outputs, cell.execution_count = [], None
    nb.metadata.pop("widgets", None)
    return nb


def static_explorer_outputs(nb: nbformat.NotebookNode, keep: tuple[str, ...]) -> nbformat.NotebookNode:
    """Each explorer's output (marked in its metadata, see apbi_lite.widgets) keeps only
    the mimetypes ``keep``: without its widget view, a page or a notebook opened with no
    kernel shows the static version instead of "Error displaying widget: model not found".
    """
    for cell in nb.cells:
        for output in cell.get("outputs", []):
            if METADATA_KEY in output.get("metadata", {}) and WIDGET_VIEW in output.get("data", {}):
                output.data = {k: v for k, v in output.data.items() if k in keep}
    return nb


def prune_widget_state(nb: nbformat.NotebookNode) -> nbformat.NotebookNode:
    """The saved widget state less the models no remaining widget view shows (an
    explorer's controls and figure, once its static version replaced it): they would only
    add to the page. No widget view left, no state."""
    saved = nb.metadata.get("widgets", {}).get("application/vnd.jupyter.widget-state+json")
    if not saved:
        return nb
    models = saved.get("state", {})
    todo = [o.data[WIDGET_VIEW]["model_id"] for c in nb.cells for o in c.get("outputs", [])
            if WIDGET_VIEW in o.get("data", {})]
    seen: set[str] = set()
    while todo:
        model = todo.pop()
        if model in seen or model not in models:
            continue
        seen.add(model)
        todo.extend(re.findall(r"IPY_MODEL_([0-9a-f]+)", json.dumps(models[model])))
    if seen:
        saved["state"] = {k: v for k, v in models.items() if k in seen}
    else:
        nb.metadata.pop("widgets")
    return nb


def execute_in_place(paths: list[Path]) -> None:
    for path in paths:
        start = time.perf_counter()
        print(f"executing {path} ...", end=" ", flush=True)
        nb = execute(nbformat.read(path, as_version=4), path.parent, env=COMMITTED_ENV)
        static_explorer_outputs(nb, COMMITTED_EXPLORER)
        nbformat.write(nb, path)
        print(f"{time.perf_counter() - start:.1f} s, {path.stat().st_size / 1024:.0f} KiB", flush=True)


def write_student_copies(paths: list[Path], out: Path) -> None:
    out.mkdir(parents=True, exist_ok=True)
    for path in paths:
        nbformat.write(strip_solutions(nbformat.read(path, as_version=4)), out / path.name)
        print(f"wrote {out / path.name}")


def copy_mathjax(static: Path, js_modules: Path = JS_MODULES) -> None:
    """Copy MathJax's SVG component (what MATHJAX_URL names) with the extensions it loads,
    not MathJax's other combined components: the book and the slides both typeset with it."""
    shutil.copytree(js_modules / "mathjax" / "es5", static / "mathjax",
                    ignore=shutil.ignore_patterns("tex-chtml*", "tex-mml*", "mml-*", "tex-svg-full.js", "*.map"))


def copy_assets(static: Path, js_modules: Path = JS_MODULES) -> None:
    """Copy MathJax, require.js and the widget renderer into the book, so pages read offline."""
    renderer = js_modules / "@jupyter-widgets" / "html-manager" / "dist"
    require = js_modules / "requirejs" / "require.js"
    if not all(p.exists() for p in (renderer / "embed-amd.js", require, js_modules / "mathjax" / "es5" / "tex-svg.js")):
        raise SystemExit(f"book: the book's scripts are missing from {js_modules}; run: npm ci --prefix book-assets")
    copy_mathjax(static, js_modules)
    shutil.copytree(renderer, static / "html-manager", ignore=shutil.ignore_patterns("*.map", "embed.js*"))
    shutil.copy(require, static / "require.js")


def exporter():
    """nbconvert's HTML exporter on the book's template, pointed at the local scripts."""
    from nbconvert import HTMLExporter

    return HTMLExporter(extra_template_basedirs=[str(TEMPLATE_DIR.parent)], template_name=TEMPLATE_DIR.name,
                        mathjax_url=MATHJAX_URL, require_js_url=REQUIRE_JS_URL, widget_renderer_url=WIDGET_RENDERER_URL)


def contents_page(title: str, heading: str, intro: str, items: list[str]) -> str:
    """A contents page (the book's, the slides'): ``title`` in the browser's tab,
    ``heading`` over the HTML ``intro``, then ``items`` (HTML, one per notebook) as a
    numbered list."""
    listed = "\n".join(f"  <li>{item}</li>" for item in items)
    return f"""<!DOCTYPE html>
<html lang="en">
<head>
<meta charset="utf-8">
<meta name="viewport" content="width=device-width, initial-scale=1.0">
<title>{html.escape(title)}</title>
<style>
  body {{ font: 16px/1.5 system-ui, sans-serif; max-width: 50em; margin: 2em auto; padding: 0 1em; color: #222; }}
  ol {{ padding-left: 1.2em; }} li {{ margin: 0.8em 0; }} li p {{ margin: 0.2em 0; color: #555; }}
  a {{ color: #1a5fb4; font-weight: 600; text-decoration: none; }}
</style>
</head>
<body>
<h1>{html.escape(heading)}</h1>
{intro}
<ol>
{listed}
</ol>
</body>
</html>
"""


def index_page(chapters: list[Chapter]) -> str:
    """The book's contents page: each notebook's title and one-line summary, linked."""
    intro = f"""<p>Notebooks on <em>Adaptive Point-Based Value Iteration for Continuous States POMDP in Goal-Directed
Imitation Learning</em> (APBI): from POMDP basics to the paper's belief, reward and backup, its
algorithms step by step, what its ambiguities mean for its numbers, the sample-count study, adaptive
sampling, and the arm pouring water.</p>
<p class="guide"><a href="{GUIDE_HREF}">The teacher's guide</a>: objectives, prerequisites, time, exercises
and discussion questions for each notebook.</p>"""
    return contents_page("apbi-lite: Adaptive Point-Based Value Iteration, a notebook book", "apbi-lite", intro,
                         [f'<a href="{c.href}">{html.escape(c.title)}</a><p>{html.escape(c.summary)}</p>'
                          for c in chapters])


def ship_notebooks(chapters: list[Chapter], work: Path) -> None:
    """Put each notebook, as committed, beside its page: the page links to it."""
    for chapter in chapters:
        shutil.copy(chapter.path, work / chapter.path.name)


def make_readable(root: Path) -> None:
    """Folders 0755 and files 0644 under ``root`` (itself made by mkdtemp, 0700): a web
    server running as another user can read the book."""
    root.chmod(0o755)
    for path in root.rglob("*"):
        path.chmod(0o755 if path.is_dir() else 0o644)


def assemble(out: Path, fill: Callable[[Path], None]) -> None:
    """Write a folder to ``out`` whole or not at all (the book, the slides): ``fill(work)``
    writes it into a temporary folder beside ``out``, which is made readable by all and
    moved into place only when ``fill`` returns. If it raises, the temporary folder goes
    and ``out`` is left as it was (absent, or the previous one whole)."""
    out.parent.mkdir(parents=True, exist_ok=True)
    work = Path(tempfile.mkdtemp(dir=out.parent, prefix=f".{out.name}."))
    try:
        fill(work)
        make_readable(work)
        if out.exists():
            shutil.rmtree(out)
        work.rename(out)
    except BaseException:
        shutil.rmtree(work, ignore_errors=True)
        raise


def cache_folder(out: Path) -> Path:
    """Where the book written to ``out`` keeps its executed notebooks: beside it."""
    return out.parent / ".jupyter-cache"


def book_runs(paths: list[Path], cache: Path) -> list[nbformat.NotebookNode]:
    """The notebooks ``paths`` as the book runs them (BOOK_ENV, widget state kept): from the
    cache folder ``cache`` where it holds them, the others executed and stored there (where
    nbval's checks read them, tests/nbval_book.py)."""
    notebooks = [nbformat.read(p, as_version=4) for p in paths]
    return executed_notebooks(paths, notebooks, partial(execute, store_widget_state=True, env=BOOK_ENV),
                              open_store(cache))


def write_book(work: Path, paths: list[Path], js_modules: Path) -> None:
    """The book of the notebooks ``paths`` written into ``work``: scripts, executed pages
    (widget state kept), contents page, teacher's guide and the notebooks themselves."""
    copy_assets(work / "static", js_modules)
    chapters = [Chapter.of(p, nbformat.read(p, as_version=4)) for p in paths]
    notebooks = [prune_widget_state(static_explorer_outputs(nb, BOOK_EXPLORER))
                 for nb in book_runs(paths, cache_folder(work))]
    export = exporter()
    for i, (chapter, nb) in enumerate(zip(chapters, notebooks)):
        nav = {"prev": chapters[i - 1] if i > 0 else None,
               "next": chapters[i + 1] if i + 1 < len(chapters) else None,
               "notebook": chapter.path.name}
        body, _ = export.from_notebook_node(nb, resources={"book_nav": nav, "metadata": {"name": chapter.title}})
        (work / chapter.href).write_text(body, encoding="utf-8")
    (work / "index.html").write_text(index_page(chapters), encoding="utf-8")
    (work / GUIDE_HREF).write_text(guide_page(chapters, notebooks), encoding="utf-8")
    ship_notebooks(chapters, work)


def build_book(folder: Path, out: Path, js_modules: Path = JS_MODULES) -> None:
    """Execute the notebooks (widget state kept) and write the book to ``out``.

    Executed notebooks are cached in ``.jupyter-cache`` beside ``out`` (see book_cache): a
    notebook runs again only when its code or the package's source changed, the stale ones
    in parallel. The book is assembled beside ``out`` and moved into place only when every
    notebook ran (see :func:`assemble`): a failing notebook raises NotebookFailed, is not
    cached, and leaves ``out`` as it was (no book, or the previous one whole).
    """
    start = time.perf_counter()
    paths = notebook_paths(folder)
    assemble(out, partial(write_book, paths=paths, js_modules=js_modules))
    print(f"book written to {out / 'index.html'} in {time.perf_counter() - start:.1f} s")


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="python -m apbi_lite.book", description=__doc__.splitlines()[0])
    sub = parser.add_subparsers(dest="command", required=True)
    p = sub.add_parser("execute", help="re-execute notebooks in place")
    p.add_argument("paths", nargs="+", help="notebooks, or a folder of them")
    p = sub.add_parser("student", help="write copies without the solutions")
    p.add_argument("folder")
    p.add_argument("out")
    p = sub.add_parser("build", help="execute the changed notebooks and write the static HTML book")
    p.add_argument("folder")
    p.add_argument("out")
    args = parser.parse_args(argv)
    try:
        if args.command == "execute":
            paths = [q for p in map(Path, args.paths) for q in (notebook_paths(p) if p.is_dir() else [p])]
            execute_in_place(paths)
        elif args.command == "student":
            write_student_copies(notebook_paths(args.folder), Path(args.out))
        else:
            build_book(Path(args.folder), Path(args.out))
    except NotebookFailed as error:  # an expected failure: one line, no traceback
        print(f"book: {error}", file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
