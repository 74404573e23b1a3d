# Two commands on a fresh machine: `make demo` (the end-to-end job) and `make test` (ruff, the docs, then the suite).
# Both create .venv if it is absent and install what they need into it.

PYTHON ?= python3
VENV   ?= .venv
PY     := $(VENV)/bin/python
PIP    := $(PY) -m pip
export MUJOCO_GL ?= egl
export PYOPENGL_PLATFORM ?= egl

.PHONY: demo test test-all lint docs format bench install clean

$(PY):
	$(PYTHON) -m venv $(VENV)

# torch: where this platform holds torch 2.13.0 locally (a CPU build on our machines) install it first, so the
# `ml` extra does not pull a multi-GB CUDA build; elsewhere pip picks the platform's normal torch.
$(VENV)/.torch: | $(PY)
	@if $(PIP) download --quiet --no-index --no-deps --dest $(VENV)/.wheels torch==2.13.0 >/dev/null 2>&1; then \
		echo "installing torch 2.13.0 from the local wheel store"; $(PIP) install --quiet torch==2.13.0; \
	else echo "no local torch 2.13.0 wheel here: pip will choose torch for this platform"; fi
	@rm -rf $(VENV)/.wheels; touch $@

$(VENV)/.installed-base: pyproject.toml | $(PY)
	$(PIP) install --quiet -e .
	@touch $@

$(VENV)/.installed-all: pyproject.toml $(VENV)/.torch | $(PY)
	$(PIP) install --quiet -e '.[ml,dev,robot,scale]'
	@touch $@ $(VENV)/.installed-base

install: $(VENV)/.installed-base

demo: $(VENV)/.installed-base
	$(VENV)/bin/lemmo demo

lint: $(VENV)/.installed-all
	$(VENV)/bin/ruff format --check src tests bench scripts
	$(VENV)/bin/ruff check src tests bench scripts

format: $(VENV)/.installed-all
	$(VENV)/bin/ruff format src tests bench scripts
	$(VENV)/bin/ruff check --fix src tests bench scripts

# the guides and the API reference (mkdocs.yml), every link and docstring reference checked (--strict)
docs: $(VENV)/.installed-all
	$(VENV)/bin/mkdocs build --strict --site-dir site

test: lint docs
	$(PY) -m pytest

test-all: $(VENV)/.installed-all
	$(PY) -m pytest -m ''

bench: $(VENV)/.installed-all
	@for b in bench/bench_*.py; do echo "== $$b"; $(PY) $$b || exit 1; done

clean:
	rm -rf $(VENV) .pytest_cache build dist site src/*.egg-info
