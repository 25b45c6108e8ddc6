# deltamix: reproduction of Garzo, Brito & Soto (confined quasi-2D granular mixture).
#
#   make figures   build every figure (Snakemake, 2 cores)
#   make test      run the whole test suite (this is what .ci/run calls)
#   make check     the fast lane: no end-to-end rebuild, browser, cluster or slow validation
#   make lab       JupyterLab on notebooks/ with the project's kernel
#   make site      the browsable site (d = 2 and d = 3) -> results/site/index.html
#   make venv      create/refresh .venv from environment.lock (run implicitly by the above)
#   make lock      regenerate environment.lock from requirements.in
#   make report    Snakemake HTML report (every figure and table) -> results/report.html
#   make browser   install Debian's chromium for the browser tests (root + apt; run by make test)
#   make slurm     install Debian's Slurm and munge for tests/test_slurm.py (root + apt; run by make test)
#   make clean     remove results/ and .snakemake/ (figures/ is kept)
#
# Needs only python3.11, pip (bundled with it) and make.  Nothing is registered
# outside .venv (the Jupyter kernel spec is installed with --sys-prefix).

SHELL       := /bin/bash
.SHELLFLAGS := -eu -o pipefail -c
.DEFAULT_GOAL := help
.DELETE_ON_ERROR:

PYTHON      ?= python3.11
VENV        := .venv
VPY         := $(VENV)/bin/python
LOCK        := environment.lock
REQS        := requirements.in
# Stamp files: the venv is rebuilt from scratch whenever environment.lock is newer.
STAMP_LOCK  := $(VENV)/.installed-from-lock
STAMP_EDIT  := $(VENV)/.installed-editable
KERNEL_NAME := deltamix
KERNEL_JSON := $(VENV)/share/jupyter/kernels/$(KERNEL_NAME)/kernel.json
PIP         := $(VPY) -m pip --disable-pip-version-check
PIP_VERBOSITY ?= -q
PIP_INSTALL := $(PIP) install $(PIP_VERBOSITY) --progress-bar off --require-hashes

# The installer: uv (pinned and hash-checked in tools.lock), in a scratch venv under build/
# (git-ignored), installs environment.lock into .venv and runs `make lock`. INSTALLER=pip
# installs environment.lock with pip alone (the same hash-checked packages, about 2 min slower).
INSTALLER   ?= uv
TOOLS_LOCK  := tools.lock
UV_VERSION  := $(shell sed -n 's/^uv==\([0-9.]*\).*/\1/p' $(TOOLS_LOCK))
UV_VENV     := build/uv-venv
UV          := $(UV_VENV)/bin/uv
# No --compile-bytecode: compiling every module of every package costs more than Python compiling,
# on first import, the modules that are used (measured: make venv 23 s without, 126 s with).
UV_INSTALL  := $(UV) pip install --quiet --require-hashes --python $(VPY)
# --no-emit-package: jsonschema's optional IRI format checker (rfc3987-syntax, pulled in only by
# jupyter-events' jsonschema[format-nongpl]) builds three Earley parsers with lark when jsonschema
# is imported: 2 s of CPU in every process that imports jsonschema (snakemake, and nbformat in
# every notebook job). No schema here uses the "iri" formats; without it jsonschema skips them.
LOCK_CMD    := pip compile --generate-hashes --python-version 3.11 $(REQS) -o $(LOCK) --no-emit-package rfc3987-syntax --no-emit-package lark

PROFILE_DIR := workflow/profiles/default
SMK_ARGS    ?=
PYTEST_ARGS ?=
# pytest-xdist workers for make test / make check (tests sharing an expensive fixture stay in one
# worker: tests/conftest.py); PYTEST_WORKERS=0 runs in this process.
PYTEST_WORKERS ?= 2
XDIST       := -n $(PYTEST_WORKERS) --dist loadgroup
LAB_ARGS    ?=
LAB_DIR     ?= notebooks
CORES       ?= 2

.PHONY: help venv figures test check lab lock report clean site browser slurm

help:
	@sed -n '3,14p' Makefile | sed 's/^# *//'

# --------------------------------------------------------------------------- venv
venv: $(STAMP_LOCK) $(STAMP_EDIT)
	@echo "==> $(VENV) is up to date with $(LOCK) ($$($(VPY) --version), $$(grep -c '^[a-z0-9]' $(LOCK)) locked packages)"

$(STAMP_LOCK): $(LOCK) $(TOOLS_LOCK)
	@command -v $(PYTHON) >/dev/null 2>&1 || { \
	  echo "ERROR: '$(PYTHON)' not found on PATH; install CPython 3.11 or run 'make PYTHON=/path/to/python3.11 ...'" >&2; exit 1; }
	@$(PYTHON) -c 'import sys; sys.exit(0 if sys.version_info[:2] == (3, 11) else 1)' || { \
	  echo "ERROR: '$(PYTHON)' is Python $$($(PYTHON) -c 'import platform; print(platform.python_version())'); environment.lock is for Python 3.11" >&2; exit 1; }
	@if [ -e $(VENV) ]; then echo "==> $(LOCK) is newer than $(VENV) (or its last install failed): rebuilding $(VENV) from scratch"; rm -rf $(VENV); fi
	@echo "==> creating $(VENV) with $$(command -v $(PYTHON))"
	$(PYTHON) -m venv $(VENV)
	@echo "==> installing the build backend (setuptools, wheel) from $(LOCK), hash-checked ($(INSTALLER))"
	awk '/^(setuptools|wheel)==/{p=1} p{print} p && !/\\$$/{p=0}' $(LOCK) > $(VENV)/build-backend.lock
	@if [ "$(INSTALLER)" = uv ]; then \
	  $(MAKE) --no-print-directory $(UV) && \
	  echo "$(UV_INSTALL) --no-deps --only-binary :all: -r $(VENV)/build-backend.lock" && \
	  $(UV_INSTALL) --no-deps --only-binary :all: -r $(VENV)/build-backend.lock; \
	elif [ "$(INSTALLER)" = pip ]; then \
	  echo "$(PIP_INSTALL) --no-deps --only-binary :all: -r $(VENV)/build-backend.lock" && \
	  $(PIP_INSTALL) --no-deps --only-binary :all: -r $(VENV)/build-backend.lock; \
	else echo "ERROR: INSTALLER=$(INSTALLER); allowed: uv (default) or pip" >&2; exit 2; fi
	@echo "==> installing exactly the packages of $(LOCK) (--no-deps: the lock is closed, pip check below), hash-checked, no build isolation (no unhashed downloads)"
	@if [ "$(INSTALLER)" = uv ]; then \
	  echo "$(UV_INSTALL) --no-deps --no-build-isolation -r $(LOCK)" && \
	  $(UV_INSTALL) --no-deps --no-build-isolation -r $(LOCK); \
	else \
	  echo "$(PIP_INSTALL) --no-deps --no-build-isolation -r $(LOCK)" && \
	  $(PIP_INSTALL) --no-deps --no-build-isolation -r $(LOCK); \
	fi
	@echo "==> checking the installed set is consistent"
	@if [ "$(INSTALLER)" = uv ]; then echo "$(UV) pip check --python $(VPY)"; $(UV) pip check --python $(VPY); \
	else echo "$(PIP) check"; $(PIP) check; fi
	@touch $@

$(STAMP_EDIT): $(STAMP_LOCK) pyproject.toml
	@echo "==> installing the deltamix package (lib/deltamix) in editable mode into $(VENV)"
	@if [ "$(INSTALLER)" = uv ]; then \
	  $(MAKE) --no-print-directory $(UV) && \
	  echo "$(UV) pip install --quiet --python $(VPY) --no-deps --no-build-isolation -e ." && $(UV) pip install --quiet --python $(VPY) --no-deps --no-build-isolation -e .; \
	else echo "$(PIP) install $(PIP_VERBOSITY) --progress-bar off --no-deps --no-build-isolation -e ." && \
	  $(PIP) install $(PIP_VERBOSITY) --progress-bar off --no-deps --no-build-isolation -e .; fi
	@touch $@

$(KERNEL_JSON): $(STAMP_LOCK)
	@echo "==> registering Jupyter kernel '$(KERNEL_NAME)' inside $(VENV) (--sys-prefix, nothing global)"
	$(VPY) -m ipykernel install --sys-prefix --name $(KERNEL_NAME) --display-name "Python 3.11 (deltamix .venv)"

# uv itself, from tools.lock (pip, hash-checked, wheels only), in its own scratch venv.
$(UV): $(TOOLS_LOCK)
	@command -v $(PYTHON) >/dev/null 2>&1 || { echo "ERROR: '$(PYTHON)' not found on PATH" >&2; exit 1; }
	@echo "==> installing uv==$(UV_VERSION) from $(TOOLS_LOCK) into $(UV_VENV) (hash-checked; the installer, not part of .venv)"
	rm -rf $(UV_VENV)
	$(PYTHON) -m venv $(UV_VENV)
	$(UV_VENV)/bin/python -m pip install --disable-pip-version-check -q --progress-bar off --require-hashes --only-binary :all: -r $(TOOLS_LOCK)
	@test "$$($(UV) --version | cut -d' ' -f2)" = "$(UV_VERSION)" || { echo "ERROR: $(UV) is not uv $(UV_VERSION)" >&2; exit 1; }
	@touch $@

# --------------------------------------------------------------------------- use
figures: venv
	@test -f Snakefile || { echo "ERROR: no Snakefile at the repository root" >&2; exit 1; }
	@if [ -f $(PROFILE_DIR)/config.yaml ]; then \
	  echo "==> snakemake --cores $(CORES) --workflow-profile $(PROFILE_DIR) $(SMK_ARGS)"; \
	  $(VENV)/bin/snakemake --cores $(CORES) --workflow-profile $(PROFILE_DIR) $(SMK_ARGS); \
	else \
	  echo "==> snakemake --cores $(CORES) $(SMK_ARGS)  (no $(PROFILE_DIR)/config.yaml)"; \
	  $(VENV)/bin/snakemake --cores $(CORES) $(SMK_ARGS); \
	fi

# The whole suite, then the 25 slowest tests (README "Tests").
test: venv browser slurm
	@echo "==> running the whole test suite: $(VPY) -m pytest $(XDIST) --durations=25 $(PYTEST_ARGS)"
	$(VPY) -m pytest $(XDIST) --durations=25 $(PYTEST_ARGS)

# The fast lane for people who change code: no end-to-end rebuild, no browser, no cluster (lanes
# set from the fixtures a test uses, tests/conftest.py), no large-sample validation (`slow`).
CHECK_MARKERS := not e2e and not browser and not cluster and not slow
check: venv
	@echo "==> the fast lane: $(VPY) -m pytest $(XDIST) -m \"$(CHECK_MARKERS)\" $(PYTEST_ARGS)"
	$(VPY) -m pytest $(XDIST) -m "$(CHECK_MARKERS)" --durations=10 $(PYTEST_ARGS)

site: venv
	@echo "==> snakemake --cores $(CORES) --workflow-profile $(PROFILE_DIR) site $(SMK_ARGS)"
	$(VENV)/bin/snakemake --cores $(CORES) --workflow-profile $(PROFILE_DIR) site $(SMK_ARGS)
	@echo "==> the site: file://$(CURDIR)/results/site/index.html"

# The browser tests (tests/test_site.py) need Debian's chromium. Installed here when missing and
# this is root with apt-get (CI is); otherwise the tests say loudly that they are skipped.
browser:
	@if command -v chromium >/dev/null 2>&1; then \
	  echo "==> $$(chromium --version 2>/dev/null) is installed (browser tests)"; \
	elif [ "$$(id -u)" = 0 ] && command -v apt-get >/dev/null 2>&1; then \
	  echo "==> installing Debian's chromium for the browser tests (apt-get, about 30-90 s)"; \
	  start=$$SECONDS; \
	  apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq chromium >/dev/null; \
	  echo "==> $$(chromium --version 2>/dev/null) installed in $$((SECONDS - start)) s"; \
	else \
	  echo "WARNING: chromium is not installed and cannot be (needs root and apt-get): the browser tests will be SKIPPED" >&2; \
	fi

# tests/test_slurm.py runs the SLURM profile on a real single-node Slurm (slurmctld, slurmd and
# munged started by the test under a temporary directory, stopped by pid). Debian's packages are
# installed here when missing and this is root with apt-get (CI is); otherwise the test says
# loudly that it is skipped. The packages' services are not started (no systemd here). apt-get
# update only when the install from the present package lists fails (from apt's cache: no network).
SLURM_PKGS  := slurmctld slurmd slurm-client munge
slurm:
	@if command -v slurmctld >/dev/null 2>&1 && command -v slurmd >/dev/null 2>&1 && \
	    command -v sbatch >/dev/null 2>&1 && command -v munged >/dev/null 2>&1; then \
	  echo "==> $$(slurmctld -V 2>/dev/null) and $$(munged -V 2>/dev/null | cut -d' ' -f1) are installed (Slurm test)"; \
	elif [ "$$(id -u)" = 0 ] && command -v apt-get >/dev/null 2>&1; then \
	  echo "==> installing Debian's $(SLURM_PKGS) for the Slurm test (apt-get, about 20-60 s)"; \
	  start=$$SECONDS; \
	  DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends $(SLURM_PKGS) >/dev/null 2>&1 || { \
	    echo "==> apt-get update (the package lists are missing or stale)"; apt-get update -qq && \
	    DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends $(SLURM_PKGS) >/dev/null; }; \
	  echo "==> $$(slurmctld -V 2>/dev/null) installed in $$((SECONDS - start)) s"; \
	else \
	  echo "WARNING: Slurm (slurmctld, slurmd, sbatch) and munge are not installed and cannot be (needs root and apt-get): the Slurm test will be SKIPPED" >&2; \
	fi

lab: venv $(KERNEL_JSON)
	@echo "==> JupyterLab on $(LAB_DIR)/ with kernel '$(KERNEL_NAME)' (Ctrl-C to stop)"
	$(VENV)/bin/jupyter lab --notebook-dir=$(LAB_DIR) --MappingKernelManager.default_kernel_name=$(KERNEL_NAME) \
	  $$( [ "$$(id -u)" = 0 ] && echo --allow-root ) $(LAB_ARGS)

# The report covers the DAG of `site`: every figure and table of both dimensions (built first).
report: site
	@echo "==> snakemake --report results/report.html site"
	$(VENV)/bin/snakemake --report results/report.html site

# --------------------------------------------------------------------------- maintenance
lock: $(REQS) $(UV)
	@echo "==> uv $(LOCK_CMD)   (existing pins are kept where allowed; delete $(LOCK) first to re-resolve everything)"
	@if [ -f $(LOCK) ]; then cp -p $(LOCK) $(LOCK).prev; fi
	$(UV) $(LOCK_CMD)
	@if [ -f $(LOCK).prev ] && cmp -s $(LOCK) $(LOCK).prev; then \
	  touch -r $(LOCK).prev $(LOCK); echo "==> $(LOCK) unchanged (mtime kept, .venv stays valid)"; \
	else echo "==> $(LOCK) changed; the next 'make venv' rebuilds $(VENV) from scratch"; fi
	@rm -f $(LOCK).prev

clean:
	@echo "==> removing results/ and .snakemake/ (figures/ is kept)"
	rm -rf results .snakemake
