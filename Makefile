# Quickstart: `make run` (bundled case study → out/: JSON, CSV, figures, report) and
# `make test` (whole suite).
PY ?= python3
VENV := .venv
BIN := $(VENV)/bin
STAMP := $(VENV)/.installed
CASE ?= case-study
# pip quiet: -qq shows errors only (a machine's pip.conf may list index folders that do not
# exist, and pip warns once per package for each); no version check.
PIP := $(BIN)/python -m pip -qq --disable-pip-version-check
export PIP_DISABLE_PIP_VERSION_CHECK := 1

.PHONY: run test bench lint clean install

$(BIN)/python:
	$(PY) -m venv $(VENV)
	$(PIP) install --upgrade pip

$(STAMP): pyproject.toml | $(BIN)/python
	$(PIP) install -e ".[test]"
	touch $(STAMP)

install: $(STAMP)

run: $(STAMP)
	$(BIN)/aotdrag run $(CASE) --out out
	$(BIN)/aotdrag report $(CASE) --out out
	$(BIN)/aotdrag broomstick case-study-bha1 --out out/bha1

# The browser test drives Debian's chromium (never `playwright install`, which downloads a
# browser): install it when it is missing and we may (root), as on a clean CI machine.
# One pytest-xdist worker per core (tests/conftest.py counts them and keeps the files that
# share an expensive fixture, and the app servers, each on one worker).
test: $(STAMP)
	@if [ ! -x /usr/bin/chromium ] && [ "$$(id -u)" = 0 ] && command -v apt-get >/dev/null; then \
		echo "installing chromium (Debian) for the browser test"; \
		apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq chromium \
			>/dev/null; fi
	$(BIN)/python -m pytest -n auto --dist loadgroup

bench: $(STAMP)
	$(BIN)/python -m pytest benchmarks --benchmark-only -p no:cacheprovider

lint: $(STAMP)
	$(BIN)/ruff check src tests

clean:
	rm -rf out .pytest_cache
