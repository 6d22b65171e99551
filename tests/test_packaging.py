"""The project's packaging: conda and pip list the same dependencies, and importing the
package stays light (no torch, meshcat or matplotlib until they are used)."""

import re
import subprocess
import sys
from pathlib import Path

import pytest
import yaml

tomllib = pytest.importorskip("tomllib")  # Python 3.11+; the package itself needs none of this

ROOT = Path(__file__).resolve().parents[1]
CONDA_NAMES = {"pytorch": "torch"}  # conda-forge name -> PyPI name


def _parse(requirement: str) -> tuple[str, str]:
    name, bound = re.fullmatch(r"([A-Za-z0-9_.\-]+)\s*(.*)", requirement.strip()).groups()
    return name.lower().replace("_", "-"), bound.replace(" ", "")


def test_environment_yml_lists_the_same_dependencies_as_pyproject():
    project = tomllib.loads((ROOT / "pyproject.toml").read_text())["project"]
    pip = [project["dependencies"], *project["optional-dependencies"].values()]
    wanted = dict(_parse(r) for group in pip for r in group)

    env = yaml.safe_load((ROOT / "environment.yml").read_text())["dependencies"]
    listed = {}
    for item in env:
        for req in item["pip"] if isinstance(item, dict) else [item]:
            name, bound = _parse(req)
            listed[CONDA_NAMES.get(name, name)] = bound
    listed.pop("pip"), listed.pop("python")
    assert listed == wanted


def test_every_dependency_has_a_lower_bound_and_no_exact_pin():
    project = tomllib.loads((ROOT / "pyproject.toml").read_text())["project"]
    for req in [*project["dependencies"], *sum(project["optional-dependencies"].values(), [])]:
        assert ">=" in req and "==" not in req, req


def test_importing_the_package_loads_no_heavy_library():
    code = ("import sys, apbi_lite, apbi_lite.cli; "
            "print(sorted(m for m in ('torch', 'pytorch_kinematics', 'meshcat', 'matplotlib') if m in sys.modules))")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout
    assert out.strip() == "[]"
