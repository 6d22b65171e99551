# One virtual environment (.venv) holds everything; every target creates it when absent.
# It is made from the lock alone: requirements/py3.X.txt for the Python that makes it
# (pip-tools, every file pinned and hashed; `make lock` refreshes them), so a fresh clone
# gets the releases the committed notebooks and records were made with. The lock's torch
# is the CPU build (requirements/pins.in), so nothing pulls a GPU build.
PYTHON ?= python3
VENV   := .venv
PY     := $(VENV)/bin/python
PYVER  := $(shell $(PYTHON) -c 'import sys; print("%d.%d" % sys.version_info[:2])' 2>/dev/null)
LOCK   := requirements/py$(PYVER).txt
STAMP  := $(VENV)/.installed
# The book's and the slides' scripts (MathJax, the widget renderer, require.js, reveal.js)
# come from npm, pinned by book-assets/package-lock.json, so the built pages need no network.
BOOK_JS := book-assets/node_modules/.package-lock.json
# JupyterLab on this machine only; as root (a container) Jupyter refuses to start without --allow-root.
# jupyter-config/ holds the pre-save hook (apbi_lite.saving) that saves a notebook as it is committed: without
# notebook 07's 1.3 MB 3-D scene, each explorer as its first figure.
LAB    := JUPYTER_CONFIG_PATH=$(CURDIR)/jupyter-config $(VENV)/bin/jupyter lab --ip=127.0.0.1 \
          $(if $(filter 0,$(shell id -u)),--allow-root)

.PHONY: help venv lock lint quick test pythons study book slides notebooks student lab lab-student bench clean

help:
	@echo "make book       build the static HTML book (build/book/), re-executing only changed notebooks"
	@echo "make slides     write reveal.js slides of every notebook (build/slides/), speaker notes from the teacher's guide"
	@echo "make lint       ruff (package, tests, benchmarks, notebooks) and mypy (package)"
	@echo "make quick      the edit loop: every test that needs no browser, notebook run or physics (under a minute)"
	@echo "make test       unit tests, notebooks under nbval, and the browser checks, across the cores"
	@echo "make pythons    the quick tier on Python 3.11, 3.12 and 3.13 (nox, each from its own lock)"
	@echo "make lock       refresh requirements/py3.X.txt to the newest releases pyproject.toml allows"
	@echo "make study      print the Table 2 study and write build/convergence.png"
	@echo "make notebooks  re-execute the notebooks in place (refresh committed outputs)"
	@echo "make student    write build/student/: the notebooks without their solutions"
	@echo "make lab        open JupyterLab on notebooks/ (127.0.0.1)"
	@echo "make lab-student  write the students' copies and open JupyterLab on them (build/student/)"
	@echo "make bench      run the benchmarks (side-by-side figures, no assertions)"
	@echo "make clean      remove build/ (the book and its notebook cache) and book-assets/node_modules"

venv: $(STAMP)

# A changed lock makes the environment anew, so that nothing it no longer lists stays behind;
# a changed pyproject.toml (entry points, tool settings) re-installs only the project.
$(VENV)/.locked: $(wildcard $(LOCK))
	@test -n "$(PYVER)" -a -f "$(LOCK)" || { echo "make: no lock for Python $(PYVER) ($(LOCK)):" \
	  "the project runs on 3.11-3.13; set PYTHON=python3.11" >&2; exit 2; }
	rm -rf $(VENV)
	$(PYTHON) -m venv $(VENV)
	$(PY) -m pip install --quiet --require-hashes --no-deps -r $(LOCK)
	touch $@

$(STAMP): $(VENV)/.locked pyproject.toml
	$(PY) -m pip install --quiet --no-deps --no-build-isolation -e .
	$(PY) -m ipykernel install --sys-prefix --name python3 >/dev/null
	touch $@

# Refresh every Python's lock (nox, noxfile.py); the committed notebooks and the stored
# records were made under the old one and must then be made again.
lock: $(STAMP)
	$(VENV)/bin/nox -s lock -- --upgrade
	@echo "The locks changed: run 'make notebooks', re-record the stored runs (see CONTRIBUTING.md) and commit them with the locks."

$(BOOK_JS): book-assets/package.json book-assets/package-lock.json
	npm ci --prefix book-assets --no-audit --no-fund --loglevel=error

lint: $(STAMP)
	$(VENV)/bin/ruff check .
	$(VENV)/bin/mypy

# pytest's options (the parallel workers, the ten slowest tests) are in pyproject.toml.
test: $(STAMP) $(BOOK_JS)
	$(PY) -m pytest tests notebooks

quick: $(STAMP)
	$(PY) -m pytest -m quick

pythons: $(STAMP)
	$(VENV)/bin/nox -s quick

study: $(STAMP)
	$(VENV)/bin/apbi-lite study --plot build/convergence.png

book: $(STAMP) $(BOOK_JS)
	$(PY) -m apbi_lite.book build notebooks build/book

slides: $(STAMP) $(BOOK_JS)
	$(PY) -m apbi_lite.slides notebooks build/slides

notebooks: $(STAMP)
	$(PY) -m apbi_lite.book execute notebooks

student: $(STAMP)
	$(PY) -m apbi_lite.book student notebooks build/student

lab: $(STAMP)
	$(LAB) notebooks

lab-student: student
	$(LAB) build/student

bench: $(STAMP)
	$(PY) -m benchmarks

clean:
	rm -rf build book-assets/node_modules
