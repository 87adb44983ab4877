# granwave build entry points (GNU make).  Needs only Python 3.11 and make: every other package
# is installed from PyPI into $(VENV) with the exact versions in constraints.txt.
#
#   make book     install, execute every chapter notebook, build book/_build/html, check offline
#   make test     install, run the full test suite, verify the committed thesis-profile data,
#                 build the book and open every page in headless Chromium (tests/test_browser.py)
#
# Variables (override on the command line, e.g. `make test VENV=/tmp/v PYTEST_WORKERS=4`):
#   VENV            virtual environment directory                       (.venv)
#   PROFILE         parameter profile the book is built with            (thesis)
#   PYTEST_WORKERS  pytest-xdist worker processes                       (2)
#   WORKERS         worker processes for `make data`                    (2)
#   PYTHON_BOOT     interpreter used to create the venv    (python3.11, else python3)
#   CHROMIUM        browser driven by Playwright in the browser test    (/usr/bin/chromium)
#   BOOK_HTML       built book that `make browser-check` opens          (book/_build/html)

SHELL := /bin/bash
.SHELLFLAGS := -eu -o pipefail -c
.DEFAULT_GOAL := help

VENV ?= .venv
PY := $(VENV)/bin/python
STAMP := $(VENV)/.installed
PYTHON_BOOT ?= $(shell command -v python3.11 2>/dev/null || command -v python3 2>/dev/null)
PIP_VERSION := $(shell sed -n 's/^pip==//p' constraints.txt)
EXTRAS ?= book,test,dask,lab,dev
PROFILE ?= thesis
PYTEST_WORKERS ?= 2
# Debian's chromium package (`make browser-deps` installs it); Playwright's own download is unused.
CHROMIUM ?= /usr/bin/chromium
BOOK_HTML ?= book/_build/html
PYTEST_ARGS ?=
WORKERS ?= 2

PIP_FLAGS := --disable-pip-version-check --no-input

# Reproducibility: fixed hash seed, non-interactive matplotlib, venv tools first on PATH.
export PYTHONHASHSEED := 0
export MPLBACKEND := Agg
export PATH := $(abspath $(VENV))/bin:$(PATH)

# CI=true (or 1/yes): quiet installers and no progress bars in the logs.
ifneq ($(filter true True TRUE 1 yes,$(CI)),)
PIP_FLAGS += --progress-bar off
export TQDM_DISABLE := 1
endif

.PHONY: help install test notebooks book book-quick book-check browser-deps browser-check data \
	bench lint lab cff-check cf-check clean distclean

help:
	@echo "make book       build the book into book/_build/html (open book/_build/html/index.html)"
	@echo "make test       run the full test suite, verify the committed thesis data, build the"
	@echo "                book and open every page in headless Chromium"
	@echo "make notebooks  execute only the chapter notebooks (quick profile)"
	@echo "make book-quick build the book with GRANWAVE_PROFILE=quick"
	@echo "make book-check check book/_build/html loads nothing from the network"
	@echo "make browser-check open every page of book/_build/html in headless Chromium"
	@echo "make browser-deps install Debian's chromium (apt-get) if $(CHROMIUM) is missing"
	@echo "make data       recompute every thesis-profile dataset (slow)"
	@echo "make bench      run benchmarks/bench_*.py"
	@echo "make lint       ruff check"
	@echo "make lab        JupyterLab in book/: the chapter pages open as notebooks (jupytext)"
	@echo "make install    only create $(VENV) and install the pinned packages"
	@echo "make clean      remove build artifacts (keeps $(VENV)); distclean also removes $(VENV)"

install: $(STAMP)

$(STAMP): pyproject.toml constraints.txt
	@if [ ! -x "$(PY)" ]; then \
	  if [ -z "$(PYTHON_BOOT)" ]; then echo "error: python3.11 not found" >&2; exit 1; fi; \
	  echo "creating $(VENV) with $(PYTHON_BOOT)"; \
	  "$(PYTHON_BOOT)" -m venv "$(VENV)"; \
	fi
	@"$(PY)" -c 'import sys; v = sys.version_info[:2]; \
	  sys.exit(0 if v == (3, 11) else "error: $(VENV) has Python %d.%d, need 3.11 (set PYTHON_BOOT)" % v)'
	"$(PY)" -m pip install $(PIP_FLAGS) "pip==$(PIP_VERSION)"
	"$(PY)" -m pip install $(PIP_FLAGS) -c constraints.txt -e ".[$(EXTRAS)]"
	touch "$@"

test: $(STAMP) browser-deps cff-check cf-check
	"$(VENV)/bin/ruff" check .
	"$(PY)" -m pytest -n $(PYTEST_WORKERS) --dist load -m "not browser" --durations=25 $(PYTEST_ARGS)
	"$(PY)" -m granwave_core.cli verify
	$(MAKE) --no-print-directory book
	GRANWAVE_REQUIRE_BOOK=1 $(MAKE) --no-print-directory browser-check

notebooks: $(STAMP)
	"$(PY)" -m pytest -m notebooks -n $(PYTEST_WORKERS) --dist load $(PYTEST_ARGS)

book: $(STAMP)
	@if [ ! -f book/ch2.md ]; then echo "error: book/ch2.md is missing" >&2; exit 1; fi
	GRANWAVE_PROFILE=$(PROFILE) "$(VENV)/bin/jupyter-book" build book --all -W --keep-going
	"$(PY)" tests/test_book_build.py book/_build/html

book-quick:
	$(MAKE) book PROFILE=quick

book-check: $(STAMP)
	"$(PY)" tests/test_book_build.py book/_build/html

# Every page of the built book in headless Chromium: console errors, images, MathJax, offline,
# cell errors (tests/browser_check.py). GRANWAVE_REQUIRE_BOOK=1 makes a missing build a failure.
browser-check: $(STAMP) browser-deps
	GRANWAVE_CHROMIUM="$(CHROMIUM)" GRANWAVE_BOOK_HTML="$(abspath $(BOOK_HTML))" \
	  "$(PY)" -m pytest -m browser tests/test_browser.py -p no:cacheprovider

# Debian's chromium for the browser test (CI runs as root; otherwise sudo if available).
browser-deps:
	@if [ -x "$(CHROMIUM)" ]; then exit 0; fi; \
	if [ "$(CHROMIUM)" != /usr/bin/chromium ]; then \
	  echo "error: CHROMIUM=$(CHROMIUM) is not an executable" >&2; exit 1; fi; \
	if ! command -v apt-get >/dev/null 2>&1; then \
	  echo "error: /usr/bin/chromium is missing and apt-get is not available: install Chromium" \
	       "and run make with CHROMIUM=/path/to/chromium" >&2; exit 1; fi; \
	if [ "$$(id -u)" -eq 0 ]; then sudo=; \
	elif command -v sudo >/dev/null 2>&1; then sudo=sudo; \
	else echo "error: /usr/bin/chromium is missing; run as root or install sudo, or run" \
	          "'apt-get install -y --no-install-recommends chromium' as root" >&2; exit 1; fi; \
	echo "installing Debian's chromium (apt-get) for the browser test"; \
	$$sudo apt-get update -qq; \
	DEBIAN_FRONTEND=noninteractive $$sudo apt-get install -y -qq --no-install-recommends chromium; \
	[ -x /usr/bin/chromium ] || { echo "error: apt-get did not install /usr/bin/chromium" >&2; exit 1; }

data: $(STAMP)
	"$(PY)" -m granwave_core.cli compute all --profile thesis --workers $(WORKERS) --recompute

bench: $(STAMP)
	@shopt -s nullglob; files=(benchmarks/bench_*.py); \
	if [ $${#files[@]} -eq 0 ]; then echo "no benchmarks/bench_*.py yet"; exit 0; fi; \
	for f in "$${files[@]}"; do echo "== $$f"; "$(PY)" "$$f"; done

lint: $(STAMP)
	"$(VENV)/bin/ruff" check .

# CITATION.cff validated by cffconvert in an environment of its own (it needs jsonschema < 4,
# which Jupyter cannot have); pins in constraints-cff.txt.
CFF_VENV ?= .venv-cff
cff-check: $(CFF_VENV)/.installed
	"$(CFF_VENV)/bin/cffconvert" --validate -i CITATION.cff

$(CFF_VENV)/.installed: constraints-cff.txt
	@if [ ! -x "$(CFF_VENV)/bin/python" ]; then "$(PYTHON_BOOT)" -m venv "$(CFF_VENV)"; fi
	"$(CFF_VENV)/bin/python" -m pip install $(PIP_FLAGS) -c constraints-cff.txt cffconvert
	touch "$@"

# Every committed dataset against the CF conventions (suite cf:1.10 of the IOOS compliance-checker,
# which bundles the standard-name table: no network) in an environment of its own, pins in
# constraints-cf.txt. tests/cf_check.py allows only the thesis's scaled units (issue 13).
CF_VENV ?= .venv-cf
cf-check: $(CF_VENV)/.installed
	"$(CF_VENV)/bin/python" tests/cf_check.py

$(CF_VENV)/.installed: constraints-cf.txt
	@if [ ! -x "$(CF_VENV)/bin/python" ]; then "$(PYTHON_BOOT)" -m venv "$(CF_VENV)"; fi
	"$(CF_VENV)/bin/python" -m pip install $(PIP_FLAGS) -c constraints-cf.txt compliance-checker
	touch "$@"

# JupyterLab on the chapter pages: Markdown files open as notebooks (jupytext's Lab extension, set
# as the default viewer in this venv's settings overrides); LAB_ARGS e.g. --no-browser --port=8899.
LAB_ARGS ?=
lab: $(STAMP)
	@mkdir -p "$(VENV)/share/jupyter/lab/settings"
	@printf '%s\n' '{"@jupyterlab/docmanager-extension:plugin": {"defaultViewers": {"markdown": "Jupytext Notebook", "myst": "Jupytext Notebook"}}}' > "$(VENV)/share/jupyter/lab/settings/overrides.json"
	cd book && GRANWAVE_PROFILE=$${GRANWAVE_PROFILE:-quick} "$(abspath $(VENV))/bin/jupyter" lab --ServerApp.ip=127.0.0.1 \
	  $$([ "$$(id -u)" -eq 0 ] && echo --allow-root) $(LAB_ARGS)

clean:
	rm -rf book/_build .pytest_cache .ruff_cache .hypothesis tests/figure_diffs
	find . -path ./$(VENV) -prune -o -name __pycache__ -type d -prune -exec rm -rf {} +

distclean: clean
	rm -rf "$(VENV)" "$(CFF_VENV)" "$(CF_VENV)" *.egg-info
