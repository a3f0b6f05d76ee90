# ladar-book: every target sets up .venv first when it is missing or older than its inputs.
SHELL := /bin/bash
PYTHON ?= $(shell command -v python3.11 || command -v python3)
VENV := .venv
BIN := $(VENV)/bin
STAMP := $(VENV)/.ladar-installed
EXTRAS := book,test,open3d,dask,ros

# QUICK=1 runs the chapters at reduced scale (what CI and the tests do); the default is full scale.
QUICK ?= 0
MODE := $(if $(filter 1 true True,$(QUICK)),quick,full)
OUT := build/$(MODE)
CHAPTERS := $(sort $(wildcard book/[0-9][0-9]_*.py))
EXECUTED := $(patsubst book/%.py,$(OUT)/notebooks/%.ipynb,$(CHAPTERS))
# The front page collects every chapter's results, so it runs after them.
FRONT := $(OUT)/notebooks/index.ipynb
PKG_SOURCES := $(shell find ladar_core -name '*.py' 2>/dev/null)
# The chapters and the tests keep the replayed quadrotor profiles (ladar_core.vehicle.builtin_profiles)
# and the Monte Carlo trials (ladar_core.evaluation.trial_cache, in LADAR_CACHE_DIR/experiments) here.
LADAR_CACHE_DIR ?= $(abspath build/cache)
CACHE_ENV := LADAR_CACHE_DIR=$(LADAR_CACHE_DIR)

.PHONY: help setup test book chapters lab bench lint clean distclean
.DEFAULT_GOAL := help

help:
	@echo "make book    execute every chapter and build the HTML book (build/html/index.html)"
	@echo "make test    run the test suite"
	@echo "make lab     open the chapters in JupyterLab"
	@echo "make bench   run the benchmarks (build/bench.json, build/drift.json, build/generality.json)"
	@echo "make lint    ruff, and the import layering contract (import-linter)"
	@echo "make clean   remove build/ (distclean also removes .venv)"
	@echo "QUICK=1      run chapters at reduced scale"

setup: $(STAMP)

$(STAMP): pyproject.toml requirements.lock
	@if ! $(BIN)/python -c 'import sys; assert sys.version_info[:2] == (3, 11)' 2>/dev/null; then \
		echo "creating $(VENV) with $(PYTHON)"; rm -rf $(VENV); $(PYTHON) -m venv $(VENV); fi
	$(BIN)/python -m pip install --quiet --upgrade pip
	$(BIN)/python -m pip install --quiet -c requirements.lock -e '.[$(EXTRAS)]'
	$(BIN)/python -c 'from ladar_core.sim.open3d_support import import_open3d; import_open3d()'
	@touch $(STAMP)

test: $(STAMP)
	$(CACHE_ENV) $(BIN)/python -m pytest

chapters: $(EXECUTED)

# The chapters run in book/, so RESULTS_DIR is given relative to it: the injected parameter cell
# (kept in the notebook the HTML offers for download) names no directory of this machine.
$(OUT)/notebooks/%.ipynb: book/%.py $(PKG_SOURCES) $(STAMP)
	@mkdir -p $(@D) $(OUT)/results
	$(BIN)/jupytext --to ipynb --output - $< | \
		$(CACHE_ENV) $(BIN)/papermill - $@ --cwd book --kernel python3 --progress-bar \
		-p QUICK $(if $(filter quick,$(MODE)),True,False) -p RESULTS_DIR ../$(OUT)/results

$(FRONT): $(EXECUTED) data/thesis_targets.md

# The book's source: the configuration, its CSS (_static) and Sphinx extension (_ext), and the
# executed notebooks with their parameter cells tagged remove-cell (book/prepare_notebooks.py).
book: $(EXECUTED) $(FRONT)
	@rm -rf $(OUT)/book-src && mkdir -p $(OUT)/book-src
	cp -r book/_config.yml book/_toc.yml book/_static book/_ext $(OUT)/book-src/
	cp $(EXECUTED) $(FRONT) $(OUT)/book-src/
	$(BIN)/python book/prepare_notebooks.py $(OUT)/book-src/*.ipynb
	$(BIN)/jupyter-book build $(OUT)/book-src --path-output $(OUT)/jb --warningiserror --keep-going
	@rm -rf build/html && cp -r $(OUT)/jb/_build/html build/html
	@echo "book: $(abspath build/html/index.html)"

lab: $(STAMP)
	$(BIN)/jupyter lab --notebook-dir=book

bench: $(STAMP)
	@mkdir -p build
	$(BIN)/python bench/run.py --output build/bench.json
	$(BIN)/python bench/drift.py --output build/drift.json
	$(BIN)/python bench/generality.py --output build/generality.json

lint: $(STAMP)
	$(BIN)/ruff check .
	$(BIN)/ruff format --check .
	$(BIN)/lint-imports

clean:
	rm -rf build .pytest_cache .ruff_cache .hypothesis

distclean: clean
	rm -rf $(VENV) *.egg-info
