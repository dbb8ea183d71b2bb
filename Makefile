# The two commands in the README: `make demo` (main job) and `make test` (the whole suite).
# Each creates .venv from nothing but Python when it is missing or when pyproject/constraints change.
PYTHON ?= python3
VENV := .venv
BIN := $(VENV)/bin
STAMP := $(VENV)/.installed

MAVPROXY_VENV := .venv-mavproxy
MAVPROXY_STAMP := $(MAVPROXY_VENV)/.installed

.PHONY: demo test lint clean mavproxy-venv gpu-bench

$(STAMP): pyproject.toml constraints.txt
	test -x $(BIN)/python || $(PYTHON) -m venv $(VENV)
	$(BIN)/python -m pip install --quiet -c constraints.txt -e '.[dev,openvino,onnx,int8,video]'
	touch $(STAMP)

# MAVProxy, a real ground station for tests/test_bridge_mavproxy.py, in its own venv: it pulls in
# opencv-python and matplotlib, which the dev extras should not carry.
$(MAVPROXY_STAMP): tests/mavproxy-requirements.txt
	test -x $(MAVPROXY_VENV)/bin/python || $(PYTHON) -m venv $(MAVPROXY_VENV)
	$(MAVPROXY_VENV)/bin/python -m pip install --quiet -r tests/mavproxy-requirements.txt
	touch $(MAVPROXY_STAMP)

mavproxy-venv: $(MAVPROXY_STAMP)

demo: $(STAMP)
	$(BIN)/companion replay

lint: $(STAMP)
	$(BIN)/ruff check .

test: $(STAMP) $(MAVPROXY_STAMP)
	$(BIN)/ruff check .
	$(BIN)/python -m pytest -q

# On a machine with a CUDA GPU whose Python already has torch (the venv pins a CPU build): the GPU rows of
# the benchmark, beside the CPU reference, written to docs/performance-gpu.md.
gpu-bench:
	PYTHONPATH=. $(PYTHON) -m detector.cli bench --widths 16 64 --backends torch-fp32 torch-cuda-fp32 \
		torch-cuda-bf16 torch-cuda-compile --weights-dir detector/weights --track-frames 30 \
		--write-docs docs/performance-gpu.md

clean:
	rm -rf $(VENV) $(MAVPROXY_VENV) .pytest_cache .ruff_cache
