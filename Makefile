# wheelrail developer tasks. Only Python 3.11 needs to be present; everything else goes into .venv.
PYTHON ?= $(shell command -v python3.11 || command -v python3)
VENV   := .venv
BIN    := $(VENV)/bin
STAMP  := $(VENV)/.installed
# the kernels compiled ahead of time (so that a short command never loads numba): rebuilt when their sources change
KERNELS := $(VENV)/.kernels
KERNEL_SOURCES := $(addprefix src/wheelrail/,tangential/_kernels.py tangential/_scalars.py tangential/_codes.py \
	parameters/layout.py lubrication.py normal/_elliptic_kernel.py tangential/_exact_kernels.py)

.PHONY: demo test bench lint format install kernels clean figures api

$(BIN)/python:
	$(PYTHON) -m venv $(VENV)
	$(BIN)/python -m pip install -q --upgrade pip

$(STAMP): $(BIN)/python pyproject.toml
	$(BIN)/python -m pip install -q -e ".[dev]"
	@touch $(STAMP)

# never fails: without a C compiler it says so and the JIT kernels are used
$(KERNELS): $(STAMP) $(KERNEL_SOURCES)
	$(BIN)/python -m wheelrail._build_kernels
	@touch $(KERNELS)

install: $(STAMP) $(KERNELS)

kernels: $(STAMP)
	$(BIN)/python -m wheelrail._build_kernels
	@touch $(KERNELS)

demo: $(STAMP) $(KERNELS)
	$(BIN)/wheelrail contact --load 14t-axle
	$(BIN)/wheelrail paper --out results
	@echo "wheelrail is installed in $(VENV): run '. $(VENV)/bin/activate' and the README's commands run as written"

test: $(STAMP) $(KERNELS)
	$(BIN)/python -m pytest -q

# the API reference (Sphinx + numpydoc, every warning an error) into docs/api/_build
api: $(STAMP)
	$(BIN)/python docs/api/build.py

# every figure of the README and docs, and the numbers they print (docs/img/figures.json, checked by the tests)
figures: $(STAMP) $(KERNELS)
	$(BIN)/python docs/make_figures.py

bench: $(STAMP) $(KERNELS)
	$(BIN)/python benchmarks/run.py

lint: $(STAMP)
	$(BIN)/ruff check src tests benchmarks examples docs
	$(BIN)/ruff format --check src tests benchmarks examples docs

format: $(STAMP)
	$(BIN)/ruff format src tests benchmarks examples docs
	$(BIN)/ruff check --fix src tests benchmarks examples docs

clean:
	rm -rf $(VENV) results .pytest_cache .benchmarks src/wheelrail/_aot_*
