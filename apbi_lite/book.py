"""The notebooks as a runnable suite and a static book.

``python -m apbi_lite.book execute notebooks``  re-execute in place (``make notebooks``)
``python -m apbi_lite.book student notebooks build/student``  copies without solutions
``python -m apbi_lite.book build notebooks build/book``  the static HTML book

Committed notebooks keep their outputs (what a reader sees on a code host, what nbval
compares) but no widget state: that is saved only into the book's pages.
"""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

import nbformat

#: The Jupyter kernel the notebooks run in (make installs it into .venv).
KERNEL = "python3"
TIMEOUT_S = 300


def notebook_paths(folder: str | Path) -> list[Path]:
    """The suite's notebooks, in order (their names start with a two-digit number)."""
    paths = sorted(p for p in Path(folder).glob("[0-9][0-9]_*.ipynb"))
    if not paths:
        raise SystemExit(f"book: no notebooks (NN_name.ipynb) in {folder}")
    return paths


def execute(nb: nbformat.NotebookNode, cwd: Path, store_widget_state: bool = False) -> nbformat.NotebookNode:
    """Run every cell in a fresh kernel; a failing cell raises (and fails the build)."""
    from nbclient import NotebookClient

    client = NotebookClient(nb, timeout=TIMEOUT_S, kernel_name=KERNEL, resources={"metadata": {"path": str(cwd)}},
                            store_widget_state=store_widget_state)
    client.execute()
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


def execute_in_place(paths: list[Path]) -> None:
    for path in paths:
        start = time.perf_counter()
        print(f"executing {path} ...", end=" ", flush=True)
        nb = execute(nbformat.read(path, as_version=4), path.parent)
        nbformat.write(nb, path)
        print(f"{time.perf_counter() - start:.1f} s, {path.stat().st_size / 1024:.0f} KiB", flush=True)


def write_student_copies(paths: list[Path], out: Path) -> None:
    out.mkdir(parents=True, exist_ok=True)
    for path in paths:
        nbformat.write(strip_solutions(nbformat.read(path, as_version=4)), out / path.name)
        print(f"wrote {out / path.name}")


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="python -m apbi_lite.book", description=__doc__.splitlines()[0])
    sub = parser.add_subparsers(dest="command", required=True)
    p = sub.add_parser("execute", help="re-execute notebooks in place")
    p.add_argument("paths", nargs="+", help="notebooks, or a folder of them")
    p = sub.add_parser("student", help="write copies without the solutions")
    p.add_argument("folder")
    p.add_argument("out")
    args = parser.parse_args(argv)
    if args.command == "execute":
        paths = [q for p in map(Path, args.paths) for q in (notebook_paths(p) if p.is_dir() else [p])]
        execute_in_place(paths)
    elif args.command == "student":
        write_student_copies(notebook_paths(args.folder), Path(args.out))
    return 0


if __name__ == "__main__":
    sys.exit(main())
