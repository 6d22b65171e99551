"""The Pythons the lock covers: ``nox -s quick`` runs the quick tier on each (``make pythons``),
``nox -s lock`` writes each one's lock (``make lock``).

Each Python has its own lock, ``requirements/py3.X.txt`` (pip-tools, every file hashed), made
from pyproject.toml's ranges and requirements/pins.in; 3.12's and 3.13's are held to the
releases 3.11's took, so that every Python runs the same releases where they exist. Where
pyenv provides the Pythons (this machine), they are put on the path for the sessions.
"""

from __future__ import annotations

import os
import re
import shutil
import subprocess
from pathlib import Path

import nox

ROOT = Path(__file__).parent
PYTHONS = ["3.11", "3.12", "3.13"]
#: The Python the committed notebooks and records were made with, whose lock the others follow.
MAIN = PYTHONS[0]
LOCK_OPTIONS = ["--quiet", "--generate-hashes", "--allow-unsafe", "--strip-extras", "--no-emit-index-url",
                "--no-emit-find-links", "--extra", "notebooks", "--extra", "robot", "--extra", "dev"]
nox.options.sessions = ["quick"]


def lock_file(python: str) -> Path:
    return ROOT / "requirements" / f"py{python}.txt"


def _pyenv_pythons() -> None:
    """Make pyenv's shims answer for every Python the sessions need (pyenv otherwise offers only its global one)."""
    if "PYENV_VERSION" in os.environ or not shutil.which("pyenv"):
        return
    installed = subprocess.run(["pyenv", "versions", "--bare"], capture_output=True, text=True).stdout.split()
    wanted = [max((v for v in installed if re.fullmatch(rf"{re.escape(p)}\.\d+", v)),
                  key=lambda v: int(v.rsplit(".", 1)[1]), default=None) for p in PYTHONS]
    if all(wanted):
        os.environ["PYENV_VERSION"] = ":".join(v for v in wanted if v)


_pyenv_pythons()


def install_locked(session: nox.Session) -> None:
    """This Python's lock exactly (no resolution, every hash checked), then the project without its dependencies."""
    session.install("--require-hashes", "--no-deps", "-r", str(lock_file(session.python)))
    session.install("--no-deps", "--no-build-isolation", "-e", ".")


@nox.session(python=PYTHONS)
def quick(session: nox.Session) -> None:
    """The quick tier (make quick): no browser, no notebook run, no physics."""
    install_locked(session)
    session.run("python", "-m", "pytest", "-m", "quick", *session.posargs)


@nox.session(python=PYTHONS)
def lock(session: nox.Session) -> None:
    """Write this Python's lock: 3.11's takes the newest releases pyproject.toml allows,
    the others follow its releases (``--upgrade`` is passed on, e.g. ``nox -s lock -- --upgrade``)."""
    session.install("pip-tools>=7.4")
    options, env = [*LOCK_OPTIONS, *session.posargs], {}
    if session.python != MAIN:
        held = session.create_tmp() + "/held.txt"
        pins = re.findall(r"^([A-Za-z0-9_.\-]+==[^\s;\\]+)", lock_file(MAIN).read_text(), re.MULTILINE)
        Path(held).write_text("\n".join(p for p in pins if not p.startswith("torch==")) + "\n")
        options += ["-c", held]
        # Without this machine's wheels (the find-links of pip's environment and user config):
        # torch==2.13.0 would match the local 2.13.0+cpu file for Python 3.11 and take its hash in
        # place of PyPI's wheels'. Made anew each time (held to 3.11's releases in any case), since
        # pip-compile keeps an old lock's hashes.
        env.update(PIP_FIND_LINKS="", PIP_CONFIG_FILE=os.devnull)
        lock_file(session.python).unlink(missing_ok=True)
    session.run("pip-compile", *options, "-o", str(lock_file(session.python).relative_to(ROOT)),
                "pyproject.toml", "requirements/pins.in", env=env)
