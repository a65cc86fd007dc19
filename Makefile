# The two commands the README gives: `make run` and `make test`. Both set the machine up first.
XVFB := xvfb-run -a -s "-screen 0 1920x1080x24"

.PHONY: setup run test stress lint bench package package-smoke

setup:
	@scripts/setup.sh

run: setup
	@if [ -n "$$DISPLAY" ] || [ -n "$$WAYLAND_DISPLAY" ]; then .venv/bin/frustum $(ARGS); \
	else echo "no display: starting Frustum on a virtual X server"; $(XVFB) .venv/bin/frustum $(ARGS); fi

test: setup
	.venv/bin/ruff check .
	$(XVFB) .venv/bin/python -m pytest $(PYTEST_ARGS)

# the long robustness probes of tests/stress (skipped by make test): 2,500 mutated scene files,
# 100 kill -9s during saves, 1,000-step undo sequences, a 2,000-frame render churn
stress: setup
	FRUSTUM_STRESS=1 $(XVFB) .venv/bin/python -m pytest tests/stress -q -s -m stress $(PYTEST_ARGS)

bench: setup
	.venv/bin/python -m bench

package: setup
	packaging/build.sh

package-smoke: package
	packaging/smoke_test.sh
