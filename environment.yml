# For conda users: the same dependencies as pyproject.toml, at the releases of the lock
# (requirements/py3.11.txt) that the committed notebooks and records were made with;
# tests/test_packaging.py keeps the three in step. conda-forge names PyTorch "pytorch"
# (its CPU build here); packages conda-forge lacks come from PyPI. Then: pip install --no-deps -e .
name: apbi-lite
channels:
  - conda-forge
dependencies:
  - python=3.11
  - pip
  - numpy=2.4.6
  - scipy=1.17.1
  - matplotlib=3.11.2
  - jupyterlab=4.7.0
  - ipykernel=7.4.0
  - ipywidgets=8.1.9
  - nbconvert=7.18.0
  - nbclient=0.11.0
  - nbformat=5.11.1
  - jupyter-cache=1.0.1
  - sympy=1.14.0
  - pytorch=2.13.0
  - pytest=9.2.0
  - pytest-xdist=3.9.0
  - filelock=4.6.1
  - hypothesis=6.177.1
  - nbval=0.11.0
  - pyyaml=6.0.5
  - psutil=7.2.2
  - ruff=0.17.8
  - mypy=2.5.0
  - nox=2026.10.20
  - pip-tools=7.7.0
  - pip:
      - pytorch-kinematics==0.10.0
      - meshcat==0.3.2
      - python-fcl==0.7.0.11
      - toppra==0.6.10
      - mujoco==4.2.0
      - playwright==1.66.0
      - pomdp-py==1.3.5.1
      - ikpy==4.2.1
