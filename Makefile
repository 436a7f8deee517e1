# kin: set-up and everyday commands. Each target works on a fresh machine with Python 3.11 and make.
PYTHON ?= python3
VENV   := .venv
BIN    := $(VENV)/bin
STAMP  := $(VENV)/.installed-stamp
NOTEBOOKS := $(sort $(wildcard notebooks/*.ipynb))
export MPLBACKEND := Agg
export PYDEVD_DISABLE_FILE_VALIDATION := 1

.PHONY: setup lab app test unit slow doctest nbval browser html bench notebooks lint clean mutants js js-check

## setup: create .venv and install the pinned environment and kin (editable)
setup: $(STAMP)

# uv (a pinned wheel from the package index) installs the ~190 pinned packages in about 10 s where pip takes two
# minutes; where uv cannot reach the index (a proxy or mirror set up for pip only), pip does the same install.
# Both write the packages' bytecode (pip by default, uv when asked): without it, where PYTHONDONTWRITEBYTECODE is
# set, every process of the tests (kernels, graders, workers) compiles sympy, scipy and the rest from source again
UV_VERSION := 0.13.15
PIP := $(BIN)/python -m pip install --quiet --disable-pip-version-check
UV  := $(BIN)/uv pip install --quiet --compile-bytecode --python $(BIN)/python
$(STAMP): environment.txt pyproject.toml
	test -x $(BIN)/python || $(PYTHON) -m venv $(VENV)
	$(PIP) uv==$(UV_VERSION) && $(UV) -r environment.txt || $(PIP) -r environment.txt
	$(PIP) --no-deps --no-build-isolation -e .
	touch $@

## lab: start JupyterLab on the notebooks (the main job), with the settings the panels need (tools/lab_settings.py)
lab: setup
	$(BIN)/python tools/lab_settings.py
	$(BIN)/jupyter lab --notebook-dir=notebooks $(if $(filter 0,$(shell id -u)),--allow-root)

## app: the lecture app: the notebooks' panels as Voila pages on http://127.0.0.1:8866/ (PORT=...), one page a
## notebook (app/*.ipynb) and a listing page; everything it loads comes from this server (tools/lecture_app.py)
PORT ?= 8866
app: setup
	$(BIN)/python tools/lecture_app.py --port $(PORT)

## test: lint, the page bundle up to date, unit and property tests, docstring examples, the slow tests, notebooks
## (nbval, strict), browser tests; one after the other (run beside the slow tests, the browser tests' waits for
## JupyterLab to reopen a notebook timed out on 2 cores)
test: setup lint js-check unit doctest slow nbval browser

lint: setup
	$(BIN)/ruff check .
	$(BIN)/ruff format --check .
	$(BIN)/pyright kin

## unit: the unit and property tests without the slow ones (a couple of minutes)
unit: setup
	$(BIN)/python -m pytest tests -q -m "not slow" -n auto

## slow: the slow tests: the exercises built and graded, the table of bad inputs (a test file per worker, so that
## the exercises are built once), Monte Carlo and symbolic checks
SLOW_TESTS  = $(BIN)/python -m pytest tests -q -m slow -n auto --dist loadfile
NBVAL_TESTS = $(BIN)/python -m pytest --nbval --nbval-current-env --nbval-sanitize-with notebooks/sanitize.cfg \
	$(NOTEBOOKS) -q -n auto --dist loadfile
slow: setup
	$(SLOW_TESTS)

doctest: setup
	$(BIN)/python -m pytest --doctest-modules kin -q

## nbval: every notebook's saved outputs against a fresh run (strict), a notebook per worker
nbval: setup
	$(NBVAL_TESTS)

## browser: the browser tests, on two workers of a JupyterLab and a Chromium each (tests/browser/conftest.py)
browser: setup
	$(BIN)/python -m pytest tests/browser -q -n 2 --dist loadgroup

## html: execute every notebook headless and write static HTML to build/html/ that works offline, opened from disk:
## each panel as the picture of its last state, MathJax copied beside the pages (tools/static_html.py)
html: setup
	$(BIN)/python tools/static_html.py --output-dir build/html $(NOTEBOOKS)

## notebooks: re-run every notebook in a fresh kernel and save it with its outputs (restart-and-run-all)
notebooks: setup
	$(BIN)/jupyter nbconvert --to notebook --execute --inplace $(NOTEBOOKS)

## bench: the speed benchmarks (not part of make test); prints a table of figures and ratios (browser panels included)
bench: setup
	$(BIN)/python -m tests.benchmarks

## mutants: mutation testing of the maths modules with mutmut (hours; not part of make test). MODULE=kin.minsnap for one,
## MUTMUT_CHILDREN=1 on a shared machine; prints the per-module table of tools/mutants_report.py at the end
MUTMUT_CHILDREN ?= 2
mutants: setup
	status=0; HYPOTHESIS_PROFILE=mutants $(BIN)/mutmut run --max-children $(MUTMUT_CHILDREN) "$(or $(MODULE),kin)*" || status=$$?; \
	$(BIN)/python tools/mutants_report.py $(if $(MODULE),--module $(MODULE)); exit $$status

## mutants-report: the per-module table of the last mutmut results (killed %, and with tests/MUTANTS.md's
## equivalent mutants counted as explained) and the names of the survivors still to kill or explain
.PHONY: mutants-report
mutants-report:
	$(BIN)/python tools/mutants_report.py $(if $(MODULE),--module $(MODULE))

## js: rebuild the panels' page bundle kin/widgets/static/panel.js from js/src with esbuild (pinned in
## js/package-lock.json); the bundle is committed, so a student's set-up needs no Node.js
js:
	cd js && npm ci --no-audit --no-fund --loglevel=error && npm run --silent build

## js-check: the committed bundle is what js/src builds to (fails if someone edited one without the other)
js-check:
	cd js && npm ci --no-audit --no-fund --loglevel=error && npx esbuild src/panel.js --bundle --format=esm --minify \
	    --target=es2020 --legal-comments=none --log-level=warning --outfile=$(CURDIR)/build/panel.check.js
	cmp build/panel.check.js kin/widgets/static/panel.js || { echo "kin/widgets/static/panel.js is stale: run make js"; exit 1; }

clean:
	rm -rf build .pytest_cache .hypothesis .ruff_cache mutants

## exercises: Otter Assign every exercise master (course/masters/) into build/exercises/<name>/ (the solutions and
## the autograder zip in autograder/; the solutions are graded) and write each student notebook, with the checks'
## helper, to notebooks/exercises/, where the course links point (commit them)
.PHONY: exercises
exercises: setup
	$(BIN)/python tools/exercises.py build

## handout: build/handout/kin-course.zip, what a teacher gives out: kin, the course notebooks and the student
## exercises, no master and no autograder (git-tracked files only: commit the student notebooks first)
.PHONY: handout
handout: setup
	$(BIN)/python tools/exercises.py handout

## bench-browser: only the panels in JupyterLab and Chromium (key press to frame, frames per second while dragging,
## release to final frame). KIN_BENCH_BASELINE=<checkout> measures another checkout; KIN_BENCH_NOTEBOOKS=01,05 limits
.PHONY: bench-browser
bench-browser: setup
	$(BIN)/python -m tests.benchmarks bench_browser
