# shapecli developer commands. Every target sets up its own virtualenv (.venv) first,
# so `make demo` and `make test` work on a fresh clone with nothing installed by hand.
PYTHON ?= python3
VENV   := .venv
BIN    := $(VENV)/bin
STAMP  := $(VENV)/.installed

.PHONY: demo test test-fast bench bench-search lint clean venv

venv: $(STAMP)

$(STAMP): pyproject.toml
	$(PYTHON) -m venv $(VENV)
	$(BIN)/python -m pip install --quiet --upgrade pip
	$(BIN)/python -m pip install --quiet -e '.[dev,step,distributed,sim]'
	touch $(STAMP)

demo: $(STAMP)
	$(BIN)/shapecli synth tasks/climbing_cam.yaml --out out/climbing_cam

test: $(STAMP)
	$(BIN)/python -m pytest -n auto --dist worksteal

# the edit loop: every test but those marked slow (under a minute on 2 cores)
test-fast: $(STAMP)
	$(BIN)/python -m pytest -n auto --dist worksteal -m "not slow"

bench: $(STAMP)
	$(BIN)/python bench/bench.py

bench-search: $(STAMP)
	$(BIN)/python bench/search.py

lint: $(STAMP)
	$(BIN)/ruff check shapecli tests bench
	$(BIN)/ruff format --check shapecli tests bench
	$(BIN)/lint-imports

clean:
	rm -rf out build dist *.egg-info .pytest_cache .ruff_cache .hypothesis
	find . -name __pycache__ -type d -prune -exec rm -rf {} +
