# The two commands the README gives: `make run` and `make test`. Both set the machine up first.
XVFB := xvfb-run -a -s "-screen 0 1920x1080x24"

.PHONY: setup run test lint bench package package-smoke

setup:
	@scripts/setup.sh

run: setup
	@if [ -n "$$DISPLAY" ] || [ -n "$$WAYLAND_DISPLAY" ]; then .venv/bin/frustum $(ARGS); \
	else echo "no display: starting Frustum on a virtual X server"; $(XVFB) .venv/bin/frustum $(ARGS); fi

test: setup
	.venv/bin/ruff check .
	$(XVFB) .venv/bin/python -m pytest $(PYTEST_ARGS)

bench: setup
	.venv/bin/python -m bench

package: setup
	packaging/build.sh

package-smoke: package
	packaging/smoke_test.sh
