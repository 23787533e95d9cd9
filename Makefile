# Two commands do all set-up on a fresh machine: `make demo` and `make test`.
# Each creates .venv when missing, installs torch first (CPU build by default; override
# TORCH_SPEC for a GPU build), then the package with its dev, ray and datasets extras at the exact versions
# of constraints.txt, then the system libraries. `make lock` rewrites constraints.txt from .venv.

SHELL := /bin/bash
PYTHON ?= python3
VENV ?= .venv
PY := $(VENV)/bin/python
PIP := $(PY) -m pip
# torch first: a plain `torch` requirement pulls a multi-GB CUDA build on a CPU-only machine.
TORCH_SPEC ?= torch==2.13.0
# Headless rendering: EGL works without a display (Mesa llvmpipe on CPU-only machines).
export MUJOCO_GL ?= egl
export PYOPENGL_PLATFORM ?= egl
STAMP := $(VENV)/.installed
# Exact versions of every package `make` installs (floors stay in pyproject.toml), so that two
# fresh machines get the same stack; tests/test_lock.py checks .venv against it.
LOCK := constraints.txt
PYTEST_ARGS ?=

.PHONY: demo test lint typecheck bench sysdeps install lock clean

$(STAMP): pyproject.toml $(LOCK)
	@test -x $(PY) || $(PYTHON) -m venv $(VENV)
	$(PIP) install --quiet --constraint $(LOCK) pip
	$(PIP) install --quiet "$(TORCH_SPEC)"
	$(PIP) install --quiet --constraint $(LOCK) -e ".[dev,ray,datasets]"
	@touch $(STAMP)

# Rewrite the lock from what .venv holds (after changing a dependency in pyproject.toml).
lock:
	@{ echo "# Exact versions installed by make (Python 3.11, Linux x86_64); floors in pyproject.toml."; \
	  echo "# Regenerate with \`make lock\` after changing a dependency."; \
	  $(PIP) freeze --all --exclude-editable | sed 's/^torch==\([0-9.]*\)+cpu$$/torch==\1/' \
	    | LC_ALL=C sort -f; } > $(LOCK)

install: $(STAMP) sysdeps

# System libraries the Python wheels load at run time (open3d: libusb-1.0).
SYSTEM_LIBS := libusb-1.0.so.0:libusb-1.0-0
sysdeps:
	@missing=""; \
	for pair in $(SYSTEM_LIBS); do \
	  lib=$${pair%%:*}; pkg=$${pair##*:}; \
	  /sbin/ldconfig -p | grep -q "$$lib" || missing="$$missing $$pkg"; \
	done; \
	if [ -n "$$missing" ]; then \
	  if [ "$$(id -u)" = 0 ]; then \
	    echo "installing system packages:$$missing"; \
	    apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq $$missing; \
	  else \
	    echo "missing system packages:$$missing"; \
	    echo "run: sudo apt-get install -y$$missing"; exit 1; \
	  fi; \
	fi

demo: install
	$(VENV)/bin/prosthesis-grasp demo --out runs/demo

lint: install
	$(VENV)/bin/ruff check .
	$(VENV)/bin/ruff format --check .

typecheck: install
	$(VENV)/bin/mypy prosthesis_grasp

test: install lint typecheck
	$(VENV)/bin/pytest -q $(PYTEST_ARGS)

bench: install
	$(PY) bench/run_all.py

clean:
	rm -rf $(VENV) runs .pytest_cache .ruff_cache .mypy_cache
