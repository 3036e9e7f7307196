# sailbot workspace. `make setup` builds .venv; `make test` runs ruff, mypy --strict on the cores and the whole test suite.
PYTHON ?= python3
VENV := .venv
PY := $(VENV)/bin/python
PIP := $(VENV)/bin/pip
PACKAGES := sail_msgs_py sail_sim sail_pilot sail_drivers sail_bringup
STAMP := $(VENV)/.sailbot-setup
REQUIREMENTS := requirements.txt requirements-optional.txt
SETUP_INPUTS := $(REQUIREMENTS) constraints.txt $(foreach p,$(PACKAGES),src/$(p)/setup.py src/$(p)/setup.cfg src/$(p)/package.xml)
KERNEL_SOURCES := $(wildcard src/sail_sim/sail_sim/*.py src/sail_sim/sail_sim/vpp/fast.py src/sail_sim/sail_sim/fields/grid.py src/sail_sim/sail_sim/aot/*.py)
AOT_STAMP := src/sail_sim/sail_sim/aot/manifest.json
PYTEST_ARGS ?=
JOBS ?= 2

.PHONY: setup test lint typecheck unit run doctor bench freeze clean

setup: $(STAMP) $(AOT_STAMP)

# The physics kernels compiled ahead of time (numba.pycc), so that a command starts without numba;
# rebuilt when a kernel source changes (until then every kernel runs through numba's JIT, same results).
$(AOT_STAMP): $(STAMP) $(KERNEL_SOURCES)
	$(PY) -m sail_sim.aot.build

$(STAMP): $(SETUP_INPUTS)
	test -x $(PY) || $(PYTHON) -m venv $(VENV)
	@# requirements-optional.txt: optional features (dask for sweeps), installed so that the tests cover them
	$(PIP) install --quiet --disable-pip-version-check $(foreach r,$(REQUIREMENTS),-r $(r)) -c constraints.txt
	$(PIP) install --quiet --disable-pip-version-check --no-deps --no-build-isolation --use-pep517 \
		$(foreach p,$(PACKAGES),-e src/$(p))
	@# Editable installs skip data_files: register the packages in the venv's ament index by hand.
	for p in $(PACKAGES); do \
		install -D -m 644 src/$$p/resource/$$p $(VENV)/share/ament_index/resource_index/packages/$$p; \
		install -D -m 644 src/$$p/package.xml $(VENV)/share/$$p/package.xml; \
	done
	@# colcon must not crawl into the venv (it holds the ROS packages' package.xml files).
	touch $(VENV)/COLCON_IGNORE
	$(PY) -c "import rclpy, sail_bringup.cli.main"
	touch $(STAMP)

lint: setup
	$(VENV)/bin/ruff check .

# mypy --strict on the cores (the files and settings are in pyproject.toml, [tool.mypy])
typecheck: setup
	$(VENV)/bin/mypy

test: setup lint typecheck
	$(VENV)/bin/pytest -n $(JOBS) -m 'not solo' $(PYTEST_ARGS)
	@# then, alone on the machine, the tests that assert the graph keeps its pace (exit 5: none selected)
	$(VENV)/bin/pytest -m solo $(PYTEST_ARGS) || test $$? -eq 5

run: setup
	$(VENV)/bin/sailbot run config/missions/default.yaml --engine graph --out bags/default-$$(date +%Y%m%d-%H%M%S) --rtf 10

doctor: setup
	$(VENV)/bin/sailbot doctor

bench: setup
	for b in bench/*.py; do $(PY) $$b || exit 1; done

# After a change to requirements*.txt: `make setup` installs it, then `make freeze` pins exactly what it resolved to.
freeze: setup
	$(PY) tools/freeze.py --out constraints.txt

clean:
	rm -rf $(VENV) build install log .pytest_cache .ruff_cache src/sail_sim/sail_sim/aot/_kernels*.so $(AOT_STAMP)
