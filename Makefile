# Build and test the SCARA robot-control book.
#   make book    build the static site into _build/html (executes every notebook); nothing to do when
#                no input of the build changed since the last successful one (make book FORCE=1 rebuilds)
#   make student build the student edition (the same book without the exercises' solutions) into
#                _build/student/html from the full build's executed notebooks, executing nothing again;
#                nothing to do when neither the full book nor book/student_edition.py changed
#   make test    unit, notebook (nbval) and browser tests; builds the book and its student edition first
#                when they are out of date
#   make native  build the C library scara/c/build/libscara.so (the generated model, the control laws and
#                the simulation in C99, with the system compiler); book and test build it first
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
# Written after a successful book build; older than any input of the build means the book is out of date.
BOOK_STAMP := _build/html/.book-stamp
# The same for the student edition, whose inputs are the full build and the script that strips it.
STUDENT_STAMP := _build/student/html/.student-stamp
# Everything the build reads: the notebooks, the prose pages and their files, the package (the notebooks
# import it, the API page documents it), the book's configuration, the vendored browser assets and the
# installed requirements. (book/student_edition.py is not read by the full build: only the student edition's.)
BOOK_INPUTS := $(shell find notebooks book scara -name '.*' -prune -o -name __pycache__ -prune -o \
	-name _vendor -prune -o -path scara/c/build -prune -o -path book/student_edition.py -prune -o -type f -print 2>/dev/null) \
	_config.yml _toc.yml

# tools of the virtualenv first (jupyter, the kernel, ffmpeg wrappers)
export PATH := $(CURDIR)/$(VENV)/bin:$(PATH)

PYTEST_ARGS := -n 2 --dist loadscope --nbval-lax \
	--nbval-sanitize-with tests/nbval_sanitize.cfg --nbval-current-env \
	-p no:randomly
# The browser tests that read the build run on two pytest-xdist workers, each with its own JupyterLab
# server, Chromium and kernel (make test runs the others beside the book build, in one process).
# tests/browser/conftest.py schedules them (its pytest_xdist_make_scheduler, whatever --dist says): the
# tests of one notebook go together to one worker, most expensive notebooks first, the built site's tests
# as one more unit; a new notebook is picked up by itself. They print the time of every test that took a second or more.
BROWSER_ARGS := -n 2 -p no:randomly --durations=0 --durations-min=1

.PHONY: all venv npm chromium native book student test lab clean distclean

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

# The C library (scara/c/Makefile): the system compiler, no network; make rebuilds what changed.
native:
	$(MAKE) -C scara/c

# The book is a file target: `make book` then `make test` executes every notebook once. The build runs
# with --all (every page rebuilt, every notebook executed: execute_notebooks: force in _config.yml) whenever
# any input changed, so a changed package module re-executes the notebooks that import it. (myst-nb's
# `cache` mode would re-execute only notebooks whose own code changed, and miss a change in scara.)
# The stamp is taken before the build starts and moved into place only after it succeeded: a file edited
# during the build, or a failed build, leaves the book out of date. FORCE=1 rebuilds whatever the stamp.
book: native $(BOOK_STAMP)

ifneq ($(FORCE),)
.PHONY: $(BOOK_STAMP) $(STUDENT_STAMP)
endif

$(BOOK_STAMP): $(BOOK_INPUTS) $(STAMP) $(VENDOR_STAMP)
	@mkdir -p _build
	@touch _build/.book-stamp.new
	$(VENV)/bin/jupyter-book build --all .
	@mv _build/.book-stamp.new $@

# The student edition: book/student_edition.py writes _build/student/src (every page the full build
# rendered, its executed copy where there is one, without the solutions; the configuration with
# execution off and a "Student edition" banner) and builds it into _build/student/html. The stamp
# works as the book's: taken before, moved into place after a successful build.
student: $(STUDENT_STAMP)

$(STUDENT_STAMP): $(BOOK_STAMP) book/student_edition.py
	@mkdir -p _build/student
	@touch _build/student/.student-stamp.new
	$(PYTHON) book/student_edition.py
	@mv _build/student/.student-stamp.new $@

# pytest exits non-zero on failures and with 5 when it collects nothing:
# both stop make.
# Each notebook executes once per `make test`: in the book build (which fails on any cell error).
# tests/test_notebook_outputs.py then makes nbval's comparison of the marked cells on the build's
# executed copies (_build/jupyter_execute) instead of executing every notebook again with
# `pytest --nbval-lax notebooks` (still the way to check one notebook while working on it).
# First every kernel of the book is compiled once into numba's cache (scara.experiments.warm_up): on a fresh
# machine the book's kernel and the two unit-test workers would otherwise compile the same kernels at the
# same time, three times over.
# The book build executes one notebook at a time and keeps about one core busy, so the tests that do not
# read the book run beside it: the unit and property tests, then the JupyterLab tests that run notebooks
# (LAB_BESIDE: the drags and the live repaints, on one worker: with the book build that keeps both cores
# busy). The book's log goes to _build/book.log and its end is printed.
# Then the student edition builds (one process, from the full build) beside the tests that read the book:
# the checked notebook outputs, then the browser tests that read the build (the site's pages, and the
# notebooks' MyST as JupyterLab renders the executed copies), and last the student edition's test
# (solutions gone, hints kept, same pages, the same widget state as the full edition's pages, whose
# sliders the browser test drives). (The site's tests run on the student edition too with
# SCARA_SITE=_build/student/html; make test leaves that out for time.)
BOOK_LOG := _build/book.log
STUDENT_LOG := _build/student.log
LAB_BESIDE := tests/browser/test_lab_force.py tests/browser/test_lab_potentials.py \
	tests/browser/test_lab.py::test_live_widgets_repaint
test: venv npm chromium native
	@mkdir -p _build
	@echo "make test: numba compiles (or loads from its cache) every kernel of the book once, before the parallel jobs"
	@$(PYTHON) -c 'import scara.experiments as e; e.warm_up()'
	@echo "make test: the book builds (log: $(BOOK_LOG)) while the unit and property tests, then the JupyterLab runs, go on"
	@$(MAKE) --no-print-directory book > $(BOOK_LOG) 2>&1 & book=$$!; \
	status=0; \
	$(PYTHON) -m pytest $(PYTEST_ARGS) --ignore=tests/browser --ignore=tests/test_notebook_outputs.py \
		--ignore=tests/test_student_edition.py tests || status=$$?; \
	$(PYTHON) -m pytest $(BROWSER_ARGS) -n 0 $(LAB_BESIDE) || status=$$?; \
	if wait $$book; then tail -n 2 $(BOOK_LOG); \
	else tail -n 80 $(BOOK_LOG); echo "make test: the book build failed (log: $(BOOK_LOG))"; exit 1; fi; \
	exit $$status
	@echo "make test: the student edition builds (log: $(STUDENT_LOG)) while the tests that read the book go on"
	@$(MAKE) --no-print-directory student > $(STUDENT_LOG) 2>&1 & student=$$!; \
	status=0; \
	$(PYTHON) -m pytest $(PYTEST_ARGS) tests/test_notebook_outputs.py || status=$$?; \
	$(PYTHON) -m pytest $(BROWSER_ARGS) tests/browser $(addprefix --deselect ,$(LAB_BESIDE)) || status=$$?; \
	if wait $$student; then tail -n 2 $(STUDENT_LOG); \
	else tail -n 80 $(STUDENT_LOG); echo "make test: the student edition failed (log: $(STUDENT_LOG))"; exit 1; fi; \
	$(PYTHON) -m pytest $(PYTEST_ARGS) tests/test_student_edition.py || status=$$?; \
	exit $$status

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
	$(MAKE) -C scara/c clean

distclean: clean
	rm -rf $(VENV) node_modules
