# meshloom: every target installs what it needs first, so each works on a fresh Debian machine.
PYTHON ?= python3
VENV   := .venv
VPY    := $(VENV)/bin/python
JOBS   ?= 2
DEMO_DIR ?= demo-output

.PHONY: all install system-deps venv test test-cpp test-python test-consumer demo bench docs clean

all: install

system-deps:
	bash scripts/install-system-deps.sh

$(VPY):
	$(PYTHON) -m venv $(VENV)

venv: $(VPY)
	$(VPY) -m pip install --quiet --upgrade pip
	$(VPY) -m pip install --quiet "scikit-build-core>=0.8" "pybind11>=2.10" "cmake>=3.18" ninja \
	    numpy scipy SimpleITK matplotlib tqdm meshio pytest hypothesis vtk

# Incremental: the CMake build tree under build/ is kept between installs.
install: system-deps venv
	$(VPY) -m pip install --quiet --no-build-isolation --no-deps .
	@$(VENV)/bin/meshloom --version

# The docs build too: a broken link, page or docstring fails the tests.
test: install test-cpp test-python test-consumer docs

test-cpp: system-deps venv
	$(VENV)/bin/cmake -S . -B build/cpp -G Ninja -DMESHLOOM_PYTHON=OFF -DCMAKE_BUILD_TYPE=Release
	$(VENV)/bin/cmake --build build/cpp -j $(JOBS)
	cd build/cpp && ../../$(VENV)/bin/ctest --output-on-failure -j $(JOBS)

test-python: install
	$(VPY) -m pytest -q

# A solver team's view: a separate CMake project that finds the installed package.
test-consumer: install
	rm -rf build/consumer
	$(VENV)/bin/cmake -S tests/consumer -B build/consumer -G Ninja \
	    -DCMAKE_PREFIX_PATH="$$($(VPY) -c 'import meshloom; print(meshloom.cmake_prefix())')"
	$(VENV)/bin/cmake --build build/consumer
	build/consumer/consumer

demo: install
	$(VENV)/bin/meshloom demo -o $(DEMO_DIR)

bench: install
	$(VPY) -m pip install --quiet scikit-image
	$(VPY) benchmarks/run.py --output BENCHMARKS.md

# The user guide and the API reference, warnings as errors. The API pages are read from the sources
# by static analysis, so this needs the docs tools only, not the C++ build.
DOCS_DIR ?= build/docs
docs: $(VPY)
	$(VPY) -m pip install --quiet -r docs/requirements.txt
	NO_MKDOCS_2_WARNING=1 DISABLE_MKDOCS_2_WARNING=true $(VPY) -m mkdocs build --strict --site-dir $(DOCS_DIR)
	@echo "docs: open $(DOCS_DIR)/index.html"

clean:
	rm -rf build $(VENV) $(DEMO_DIR)
