"""Saving notebook 07 from JupyterLab (``make lab``) leaves its 1.3 MB scene out of the file:
the Jupyter server's pre-save hook (``jupyter-config/``, :mod:`apbi_lite.saving`) puts a
short note in its place, while the notebook open in the browser keeps showing the scene;
the explorer's output keeps only its picture and text (tests/test_saving.py)."""

import json
import os
import subprocess
import sys
import time
import urllib.request
from pathlib import Path

import nbformat
import pytest

from apbi_lite.book import COMMITTED_EXPLORER
from apbi_lite.robot.scene import embed, notebook_html, strip_scenes
from apbi_lite.widgets import METADATA_KEY, WIDGET_VIEW
from tests.conftest import free_port, until_parent_dies

ROOT = Path(__file__).resolve().parents[2]
NOTEBOOK = ROOT / "notebooks" / "07_arm_pour.ipynb"
PAGE = ("<!DOCTYPE html><html><body><script>var viewer = new MeshCat.Viewer();" + "x" * 1_300_000
        + "</script></body></html>")


def _as_run_in_lab() -> nbformat.NotebookNode:
    """Notebook 07 as JupyterLab holds it after a run: the scene's cell shows the page inline."""
    nb = nbformat.read(NOTEBOOK, as_version=4)
    cell = next(c for c in nb.cells if c.cell_type == "code" and "notebook_html(" in c.source)
    cell.outputs = [nbformat.v4.new_output("stream", name="stdout", text="static page: 1.30 MB\n"),
                    nbformat.v4.new_output("display_data", data={"text/html": embed(PAGE), "text/plain": "<HTML>"})]
    explorer = next(c for c in nb.cells if c.cell_type == "code" and "PourExplorer(" in c.source)
    view = {"model_id": "aa11", "version_major": 2, "version_minor": 0}
    explorer.outputs = [nbformat.v4.new_output("execute_result", execution_count=1,
                                               data={WIDGET_VIEW: view, "image/png": "iVBORw0=",
                                                     "text/plain": "3-D pour explorer (needs a running kernel)"},
                                               metadata={METADATA_KEY: {"explorer": "3-D pour explorer"}})]
    return nb


@pytest.fixture(scope="module")
def ran_in_lab():
    if not NOTEBOOK.exists():
        pytest.skip("notebook 07 not found next to the tests")
    return _as_run_in_lab()


def test_the_hook_replaces_only_the_embedded_scene(ran_in_lab):
    before = json.loads(nbformat.writes(ran_in_lab))
    model = {"type": "notebook", "content": json.loads(nbformat.writes(ran_in_lab))}
    strip_scenes(model=model, path="07_arm_pour.ipynb", contents_manager=None)
    after = model["content"]
    assert len(json.dumps(before)) > 1_300_000 > 1_000_000 > len(json.dumps(after))
    changed = [(b, a) for cb, ca in zip(before["cells"], after["cells"]) for b, a in
               zip(cb.get("outputs", []), ca.get("outputs", [])) if b != a]
    assert len(changed) == 1  # the scene's display, nothing else
    html = "".join(changed[0][1]["data"]["text/html"])
    assert "MeshCat" not in html and "left out of this copy" in html and "1.3 MB" in html


def test_the_hook_leaves_other_files_and_notebooks_without_a_scene_alone(monkeypatch):
    text = {"type": "file", "content": embed(PAGE)}
    strip_scenes(model=text, path="page.txt")
    assert text["content"] == embed(PAGE)
    monkeypatch.setenv("APBI_LITE_INLINE_SCENE", "0")  # the committed copy's note
    outputs = [nbformat.v4.new_output("display_data", data={"text/html": html}) for html in
               (notebook_html(PAGE), "<p>a figure</p>")]
    nb = nbformat.v4.new_notebook(cells=[nbformat.v4.new_code_cell(outputs=outputs)])
    model = {"type": "notebook", "content": json.loads(nbformat.writes(nb))}
    strip_scenes(model=model)
    assert model["content"] == json.loads(nbformat.writes(nb))


def test_a_notebook_saved_through_the_configured_server_leaves_the_scene_out(ran_in_lab, tmp_path):
    """A Jupyter server started as ``make lab`` starts it (JUPYTER_CONFIG_PATH=jupyter-config)
    saves the notebook run in the browser without the scene."""
    port, token = free_port(), "test-token"
    env = {**os.environ, "JUPYTER_CONFIG_PATH": str(ROOT / "jupyter-config"), "JUPYTER_RUNTIME_DIR": str(tmp_path),
           "PYTHONPATH": os.pathsep.join([str(ROOT), os.environ.get("PYTHONPATH", "")])}
    server = subprocess.Popen(until_parent_dies([sys.executable, "-m", "jupyter_server", "--allow-root",
                                                 "--ServerApp.ip=127.0.0.1", f"--ServerApp.port={port}",
                                                 "--ServerApp.port_retries=0", f"--IdentityProvider.token={token}",
                                                 "--ServerApp.open_browser=False", f"--ServerApp.root_dir={tmp_path}"]),
                              env=env, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    url = f"http://127.0.0.1:{port}/api/contents/07_arm_pour.ipynb"
    headers = {"Authorization": f"token {token}", "Content-Type": "application/json"}
    try:
        deadline = time.monotonic() + 120
        while True:
            try:
                urllib.request.urlopen(urllib.request.Request(f"http://127.0.0.1:{port}/api/status", headers=headers))
                break
            except OSError:
                assert server.poll() is None and time.monotonic() < deadline, "the Jupyter server did not start"
                time.sleep(0.3)
        body = json.dumps({"type": "notebook", "format": "json", "content": json.loads(nbformat.writes(ran_in_lab))})
        assert len(body) > 1_300_000
        request = urllib.request.Request(url, data=body.encode(), headers=headers, method="PUT")
        urllib.request.urlopen(request).read()
    finally:
        server.terminate()
        try:
            server.wait(timeout=30)
        except subprocess.TimeoutExpired:
            server.kill()
            server.wait()
    saved = tmp_path / "07_arm_pour.ipynb"
    assert saved.stat().st_size < 1_000_000
    text = saved.read_text()
    assert "MeshCat" not in text and "left out of this copy" in text
    assert WIDGET_VIEW not in text  # the explorer's view, whose state is not saved, is gone too (apbi_lite.saving)
    nb = nbformat.read(saved, as_version=4)
    explorer = next(c for c in nb.cells if c.cell_type == "code" and "PourExplorer(" in c.source)
    assert [set(o.data) for o in explorer.outputs] == [set(COMMITTED_EXPLORER)]
    assert nbformat.validate(nb) is None
