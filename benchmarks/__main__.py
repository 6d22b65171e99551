"""Run the benchmarks: ``python -m benchmarks [NAME ...]`` (``make bench``: all but those
run only on request, :data:`ON_REQUEST`).

Each ``bench_*.py`` module here has a ``main()`` that prints side-by-side figures from
one run. They report, they do not assert: timings on a shared machine are noisy.
"""

import importlib
import pkgutil
import sys
from pathlib import Path

#: Run only when named: ``tests`` runs the whole test suite from cold (minutes, and it
#: clears the book's cache of executed notebooks).
ON_REQUEST = {"bench_tests"}


def main(argv: list[str]) -> int:
    names = sorted(m.name for m in pkgutil.iter_modules([str(Path(__file__).parent)]) if m.name.startswith("bench_"))
    chosen = [f"bench_{a.removeprefix('bench_')}" for a in argv] or [n for n in names if n not in ON_REQUEST]
    unknown = sorted(set(chosen) - set(names))
    if unknown:
        print(f"benchmarks: unknown benchmark {', '.join(unknown)}; choose from {', '.join(names)}", file=sys.stderr)
        return 2
    for name in chosen:
        print(f"== {name}", flush=True)
        importlib.import_module(f"benchmarks.{name}").main()
        print(flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
