# The two commands in the README: `make demo` (main job) and `make test` (the whole suite).
# Each creates .venv from nothing but Python when it is missing or when pyproject/constraints change.
PYTHON ?= python3
VENV := .venv
BIN := $(VENV)/bin
STAMP := $(VENV)/.installed

MAVPROXY_VENV := .venv-mavproxy
MAVPROXY_STAMP := $(MAVPROXY_VENV)/.installed

.PHONY: demo test lint clean mavproxy-venv

$(STAMP): pyproject.toml constraints.txt
	test -x $(BIN)/python || $(PYTHON) -m venv $(VENV)
	$(BIN)/python -m pip install --quiet -c constraints.txt -e '.[dev,openvino,onnx,int8]'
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

clean:
	rm -rf $(VENV) $(MAVPROXY_VENV) .pytest_cache .ruff_cache
