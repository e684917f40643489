# ORIL-ROS front door. `make demo` and `make test` are the two commands of
# README.md: each installs missing Debian packages, builds, and runs.
.PHONY: demo demo-camera test test-load study build deps lint format clean help

help:
	@echo "make demo   install deps, build, run the demo pipeline"
	@echo "make demo-camera  the same from camera + joints only (reach, ~38 min)"
	@echo "make test   install deps, build, run every gtest/rostest + lint"
	@echo "make test-load  the same with two CPU hogs (stress-ng) running beside it"
	@echo "make study  install deps, build, run the paper's experiments (hours; resumable)"
	@echo "make build  install deps and build the catkin workspace (ws/)"
	@echo "make lint   catkin_lint + clang-format check"
	@echo "make format clang-format our C++ sources in place"
	@echo "make clean  remove the workspace (ws/)"

deps:
	@scripts/install_deps.sh

build: deps
	@scripts/build.sh

demo: build
	@scripts/demo.sh

# Its own run folder, so that it never resumes in the state demo's.
demo-camera: build
	@scripts/demo.sh --config oril_bringup/config/demo_camera.yaml \
	  --run-dir "$${ORIL_DEMO_DIR:-$${ROS_HOME:-$$HOME/.ros}/oril_demo_camera}"

test: build
	@scripts/test.sh

test-load: build
	@scripts/test_load.sh

study: build
	@scripts/study.sh

lint:
	@scripts/lint.sh

format:
	@scripts/lint.sh --fix

clean:
	rm -rf ws
