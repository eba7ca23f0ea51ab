# Build and test the SCARA robot-control book.
#   make book    build the static site into _build/html (executes every notebook)
#   make test    unit, notebook (nbval) and browser tests; builds the book first
#   make lab     open the notebooks in JupyterLab
#   make clean   remove the build outputs (make distclean also removes .venv and node_modules)

SHELL := /bin/bash
.SHELLFLAGS := -euo pipefail -c
.DEFAULT_GOAL := all

VENV   := .venv
PYTHON := $(VENV)/bin/python
STAMP  := $(VENV)/.stamp
NPM_STAMP    := node_modules/.package-lock.json
VENDOR_STAMP := book/_vendor/.stamp
CHROMIUM := /usr/bin/chromium

# tools of the virtualenv first (jupyter, the kernel, ffmpeg wrappers)
export PATH := $(CURDIR)/$(VENV)/bin:$(PATH)

PYTEST_ARGS := -n 2 --dist loadscope --nbval-lax \
	--nbval-sanitize-with tests/nbval_sanitize.cfg --nbval-current-env \
	-p no:randomly

.PHONY: all venv npm chromium book test lab clean distclean

all: book

# Python environment: created once, reinstalled when the requirements change.
venv: $(STAMP)

$(STAMP): requirements.txt pyproject.toml
	@test -x $(PYTHON) || python3 -m venv $(VENV)
	$(PYTHON) -m pip install -r requirements.txt
	$(PYTHON) -m pip install -e .
	@touch $@

# Browser assets (widget manager, MathJax) from the pinned npm lockfile,
# copied into book/_vendor where the book build picks them up.
npm: $(VENDOR_STAMP)

$(NPM_STAMP): package.json package-lock.json
	npm ci --ignore-scripts --no-audit --no-fund
	@touch $@

$(VENDOR_STAMP): $(NPM_STAMP) book/vendor.py
	python3 book/vendor.py
	@touch $@

# Debian's Chromium for the browser test (Playwright never downloads a browser).
chromium:
	@if [ ! -x $(CHROMIUM) ]; then \
		if [ "$$(id -u)" = 0 ]; then sudo=; else sudo=sudo; fi; \
		$$sudo apt-get update; \
		$$sudo env DEBIAN_FRONTEND=noninteractive apt-get install -y chromium fonts-dejavu-core; \
	fi

book: venv npm
	$(VENV)/bin/jupyter-book build --all .

# pytest exits non-zero on failures and with 5 when it collects nothing:
# both stop make.
# Each notebook executes once per `make test`: in the book build (which fails on any cell error).
# tests/test_notebook_outputs.py then makes nbval's comparison of the marked cells on the build's
# executed copies (_build/jupyter_execute) instead of executing every notebook again with
# `pytest --nbval-lax notebooks` (still the way to check one notebook while working on it).
# The browser test runs after the rest, on its own.
test: venv npm chromium book
	$(PYTHON) -m pytest $(PYTEST_ARGS) --ignore=tests/browser tests
	$(PYTHON) -m pytest -p no:randomly tests/browser

# JupyterLab on 127.0.0.1 with the local-only settings of .jupyter/ (no news, update check or PyPI
# listing); the kernels import this checkout's scara. --allow-root when run as root.
lab: venv
	@echo "JupyterLab listens on 127.0.0.1 only. Open the http://127.0.0.1:PORT/lab/tree/notebooks?token=..."
	@echo "URL printed below in a browser on this machine (from elsewhere: ssh -L PORT:127.0.0.1:PORT this-host)."
	@echo "Stop it with Ctrl-C twice."
	@JUPYTER_CONFIG_DIR=$(CURDIR)/.jupyter PYTHONPATH=$(CURDIR) $(VENV)/bin/jupyter lab \
		--ServerApp.root_dir=$(CURDIR) --LabApp.default_url=/lab/tree/notebooks \
		$$(if [ "$$(id -u)" = 0 ]; then echo --allow-root; fi)

clean:
	rm -rf _build book/_vendor .jupyter_cache .pytest_cache .hypothesis

distclean: clean
	rm -rf $(VENV) node_modules
