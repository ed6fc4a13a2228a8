# The two commands of the quick start, `make demo` and `make test`, are self-sufficient on a
# fresh Debian 12/13 machine: they install missing Debian packages, create .venv, build and
# install envmap (with its test extras) and run. A second run reuses what is built.

PYTHON ?= python3
VENV := .venv
PY := $(VENV)/bin/python
BUILD_DIR := build/release
JOBS ?= $(shell nproc 2>/dev/null || echo 2)
DEMO_DIR ?= demo-output

export CMAKE_BUILD_PARALLEL_LEVEL := $(JOBS)

.PHONY: demo test install apt venv lint format sanitize bench clean

apt:
	@bash third_party/install-apt.sh

$(VENV)/.deps: pyproject.toml | apt
	@test -x $(PY) || $(PYTHON) -m venv $(VENV)
	$(PY) -m pip install -q --upgrade "pip>=23"
	$(PY) -m pip install -q "scikit-build-core>=0.10" "pybind11>=2.12" "cmake>=3.25" ninja
	@touch $@

venv: $(VENV)/.deps

# Non-editable install into .venv; the CMake build tree is kept in $(BUILD_DIR), so a rebuild is incremental.
install: venv
	$(PY) -m pip install -q --no-build-isolation \
	  -C build-dir=$(BUILD_DIR) -C cmake.build-type=Release \
	  -C cmake.define.ENVMAP_BUILD_TESTS=ON -C cmake.define.ENVMAP_BUILD_APPS=ON \
	  ".[test]"

demo: install
	$(VENV)/bin/envmap demo --output $(DEMO_DIR)

test: install
	$(VENV)/bin/ctest --test-dir $(BUILD_DIR) --output-on-failure -j $(JOBS)
	$(PY) -m pytest -q

# AddressSanitizer + UndefinedBehaviorSanitizer: the C++ tests, then the Python suite against the
# sanitized extension with the ASan runtime preloaded (leak checks off there: CPython keeps some
# allocations alive until exit by design). UBSan stops at the first finding.
SANITIZE_DIR := build/sanitize
SANITIZE_ENV := UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1

sanitize: install
	PATH="$(abspath $(VENV))/bin:$$PATH" $(VENV)/bin/cmake -S . -B $(SANITIZE_DIR) -G Ninja \
	  -DCMAKE_BUILD_TYPE=Release -DENVMAP_SANITIZE=ON -DENVMAP_BUILD_TESTS=ON -DPython_EXECUTABLE=$(abspath $(PY))
	$(VENV)/bin/cmake --build $(SANITIZE_DIR) --target envmap_tests _core envmap-render
	$(SANITIZE_ENV) $(VENV)/bin/ctest --test-dir $(SANITIZE_DIR) --output-on-failure -j $(JOBS)
	$(SANITIZE_ENV) LD_PRELOAD="$$($(CXX) -print-file-name=libasan.so)" ASAN_OPTIONS=detect_leaks=0 \
	  ENVMAP_DEV_BUILD=$(abspath $(SANITIZE_DIR)) PYTHONPATH=python $(PY) -m pytest -q

RUFF := "ruff==0.17.7"

lint: venv
	$(PY) -m pip install -q $(RUFF)
	$(PY) -m ruff check python tests bench
	$(PY) -m ruff format --check python tests bench

format: venv
	$(PY) -m pip install -q $(RUFF)
	$(PY) -m ruff format python tests bench
	$(PY) -m ruff check --fix python tests bench

bench: install
	$(PY) -m pip install -q ".[bench]" --no-build-isolation -C build-dir=$(BUILD_DIR)
	$(PY) bench/convert.py
	$(PY) bench/render.py

clean:
	rm -rf build $(DEMO_DIR)
