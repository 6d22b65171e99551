"""The project's packaging: the lock pins every dependency and is what the environment
holds, conda and pip list the same dependencies at the lock's releases, the Pythons claimed
are the ones locked, and importing the package stays light (no torch, meshcat or
matplotlib until they are used)."""

import importlib.metadata
import re
import subprocess
import sys
import tomllib
from pathlib import Path

import yaml
from packaging.markers import Marker
from packaging.specifiers import SpecifierSet

ROOT = Path(__file__).resolve().parents[1]
CONDA_NAMES = {"pytorch": "torch"}  # conda-forge name -> PyPI name
PROJECT = tomllib.loads((ROOT / "pyproject.toml").read_text())["project"]
PYTHON = f"{sys.version_info.major}.{sys.version_info.minor}"
#: What the lock files cover, one per Python (noxfile.py makes them).
LOCKED_PYTHONS = sorted(p.stem.removeprefix("py") for p in (ROOT / "requirements").glob("py3.*.txt"))


def _name(name: str) -> str:
    return re.sub(r"[-_.]+", "-", name).lower()


def _parse(requirement: str) -> tuple[str, str]:
    name, bound = re.fullmatch(r"([A-Za-z0-9_.\-]+)\s*(.*)", requirement.strip()).groups()
    return _name(name), bound.replace(" ", "")


def locked(python: str = PYTHON) -> dict[str, str]:
    """The lock of ``python``: each package's name and version, where its marker holds for
    that Python (on this platform)."""
    text = (ROOT / "requirements" / f"py{python}.txt").read_text()
    that_python = {"python_version": python, "python_full_version": f"{python}.0"}
    pins = {}
    for name, version, marker in re.findall(r"^([A-Za-z0-9_.\-]+)==([^\s;\\]+)\s*(?:;([^\\\n]*))?", text, re.M):
        if not marker.strip() or Marker(marker.strip()).evaluate(that_python):
            pins[_name(name)] = version
    return pins


def _dependencies() -> list[str]:
    return [*PROJECT["dependencies"], *sum(PROJECT["optional-dependencies"].values(), [])]


def test_the_environment_is_the_lock():
    """What `make` installed is the lock of this Python, exactly: nothing missing, nothing
    else, no other release (the project itself aside)."""
    installed = {_name(d.metadata["Name"]): d.version for d in importlib.metadata.distributions()}
    installed.pop("apbi-lite")
    pins = locked()
    assert {n: v for n, v in installed.items() if pins.get(n) != v} == {}, "installed but not as locked"
    assert sorted(set(pins) - set(installed)) == [], "locked but not installed"


def test_the_lock_pins_every_dependency_within_pyproject_ranges_and_hashes_every_file():
    for python in LOCKED_PYTHONS:
        text = (ROOT / "requirements" / f"py{python}.txt").read_text()
        pins = dict(re.findall(r"^([A-Za-z0-9_.\-]+)==([^\s;\\]+)", text, re.M))
        pins = {_name(n): v for n, v in pins.items()}
        for requirement in _dependencies():
            name, bound = _parse(requirement)
            assert name in pins and pins[name] in SpecifierSet(bound), f"py{python}: {requirement} -> {pins.get(name)}"
        entries = re.split(r"\n(?=[A-Za-z0-9])", text.split("\n\n", 1)[-1] if text.startswith("#") else text)
        unhashed = [e.split()[0] for e in entries if "==" in e and "--hash=sha256:" not in e]
        assert unhashed == [], f"py{python}: no hash for {unhashed}"


def test_the_pythons_claimed_are_the_pythons_locked():
    claimed = SpecifierSet(PROJECT["requires-python"])
    assert LOCKED_PYTHONS == ["3.11", "3.12", "3.13"]
    assert all(f"{p}.0" in claimed for p in LOCKED_PYTHONS)
    assert "3.10.0" not in claimed and "3.14.0" not in claimed  # mujoco needs 3.11; nothing locks 3.14
    noxfile = (ROOT / "noxfile.py").read_text()
    assert f"PYTHONS = {LOCKED_PYTHONS!r}".replace("'", '"') in noxfile


def test_environment_yml_lists_the_same_dependencies_as_pyproject_at_the_locks_releases():
    wanted = {_parse(r)[0] for r in _dependencies()}
    env = yaml.safe_load((ROOT / "environment.yml").read_text())["dependencies"]
    listed = {}
    for item in env:
        for req in item["pip"] if isinstance(item, dict) else [item]:
            name, version = re.fullmatch(r"([A-Za-z0-9_.\-]+)(?:==?(\S+))?", req).groups()
            listed[CONDA_NAMES.get(_name(name), _name(name))] = version
    assert listed.pop("python") == "3.11" and listed.pop("pip") is None
    assert set(listed) == wanted
    pins = locked("3.11")
    assert {n: v for n, v in listed.items() if v != pins[n].split("+")[0]} == {}


def test_every_dependency_has_a_lower_bound_and_no_exact_pin():
    for req in _dependencies():
        assert ">=" in req and "==" not in req, req


def test_importing_the_package_loads_no_heavy_library():
    code = ("import sys, apbi_lite, apbi_lite.cli; "
            "print(sorted(m for m in ('torch', 'pytorch_kinematics', 'meshcat', 'matplotlib') if m in sys.modules))")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout
    assert out.strip() == "[]"
