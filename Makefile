# Two entry points that work on a fresh machine with Python 3.11 and make:
#   make demo   - a small real simulation: plot + summary in out/demo
#   make test   - the test suite (what CI runs)
PYTHON ?= $(shell command -v python3.11 || command -v python3)
VENV   := .venv
BIN    := $(VENV)/bin
STAMP  := $(VENV)/.lmpdem-installed

$(STAMP): pyproject.toml setup.py $(wildcard lmpdem/_plugin/*)
	test -x $(BIN)/python || $(PYTHON) -m venv $(VENV)
	$(BIN)/python -m pip install --quiet --upgrade pip
	$(BIN)/python -m pip install --quiet -e ".[test]"
	touch $(STAMP)

.PHONY: install demo test verify clean
install: $(STAMP)

demo: $(STAMP)
	$(BIN)/lmpdem demo -o out/demo --overwrite

test: $(STAMP)
	$(BIN)/pytest -q -n auto --dist loadfile

verify: $(STAMP)
	$(BIN)/lmpdem verify

clean:
	rm -rf $(VENV) build *.egg-info lmpdem/_lib/*.so out
