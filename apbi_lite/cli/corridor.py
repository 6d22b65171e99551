"""The ``apbi-lite corridor`` subcommand: Porta et al.'s corridor solved both ways,
continuous Perseus with Gaussian-mixture alphas and discrete Perseus on a grid, and
their policies run in one simulator (:mod:`apbi_lite.corridor.compare`).

``add_parser`` builds the subcommand; ``run`` does the work, with progress on stderr.
The main CLI turns an ``InputError`` into one line on stderr and exit status 2.
"""

from __future__ import annotations

import argparse
import json
import sys

from apbi_lite.corridor.compare import Settings, compare
from apbi_lite.corridor.mixtures import COMPRESSIONS
from apbi_lite.corridor.model import corridor, load_corridor

DEFAULTS = Settings()


def add_parser(subparsers: argparse._SubParsersAction) -> argparse.ArgumentParser:
    """Add ``corridor [CORRIDOR.json] [--beliefs N] [--components K] [--max-stages I]
    [--tolerance T] [--compression C] [--grid-points G] [--runs R] [--steps T]
    [--long-steps L] [--seed S] [--json]``."""
    p = subparsers.add_parser(
        "corridor", help="continuous-state PBVI (Gaussian-mixture alphas) against discrete PBVI on a grid",
        description="Solve Porta et al.'s corridor with Perseus twice: with Gaussian-mixture alpha-functions "
                    "(closed-form backups, compressed to K components) and on a grid with the primer's discrete "
                    "solver, over the same belief set; then run both policies and a random one in one simulator "
                    "with fixed seeds.")
    p.add_argument("model", nargs="?", metavar="CORRIDOR.json",
                   help="corridor file (default: the shipped apbi_lite/data/corridor.json)")
    p.add_argument("--beliefs", type=int, default=DEFAULTS.beliefs,
                   help=f"beliefs gathered by random runs (default {DEFAULTS.beliefs})")
    p.add_argument("--components", type=int, default=DEFAULTS.components,
                   help=f"components K of each alpha-function (default {DEFAULTS.components})")
    p.add_argument("--max-stages", type=int, default=DEFAULTS.max_stages,
                   help=f"Perseus stages of each solver at most (default {DEFAULTS.max_stages})")
    p.add_argument("--tolerance", type=float, default=DEFAULTS.tolerance,
                   help="each solver stops when no belief's value changes by this much in a stage "
                        f"(default {DEFAULTS.tolerance:g})")
    p.add_argument("--compression", choices=COMPRESSIONS, default=DEFAULTS.compression,
                   help="how a backed-up alpha-function is reduced to K components: Goldberger-Roweis clustering "
                        "with the clusters' weights summed, or with least-squares weights (the L2 projection "
                        f"onto the clusters) (default {DEFAULTS.compression})")
    p.add_argument("--grid-points", type=int, default=DEFAULTS.grid_points,
                   help=f"states of the discretised corridor (default {DEFAULTS.grid_points})")
    p.add_argument("--runs", type=int, default=DEFAULTS.runs,
                   help=f"simulated runs of each policy (default {DEFAULTS.runs})")
    p.add_argument("--steps", type=int, default=DEFAULTS.steps,
                   help=f"steps of the short return, the paper's (default {DEFAULTS.steps})")
    p.add_argument("--long-steps", type=int, default=DEFAULTS.long_steps,
                   help=f"steps of each run, for the long return, a policy's value (default {DEFAULTS.long_steps})")
    p.add_argument("--seed", type=int, default=DEFAULTS.seed, help=f"random seed (default {DEFAULTS.seed})")
    p.add_argument("--json", action="store_true", help="print one JSON object")
    p.set_defaults(run=run)
    return p


def run(args: argparse.Namespace) -> int:
    """Do ``corridor`` for parsed ``args``: a JSON object or the comparison's text."""
    settings = Settings(beliefs=args.beliefs, components=args.components, max_stages=args.max_stages,
                        tolerance=args.tolerance, compression=args.compression, seed=args.seed,
                        grid_points=args.grid_points, runs=args.runs, steps=args.steps, long_steps=args.long_steps)
    model = load_corridor(args.model) if args.model else corridor()
    result = compare(model, settings, progress=lambda line: print(line, file=sys.stderr, flush=True))
    print(json.dumps(result.to_dict()) if args.json else result.report())
    return 0
