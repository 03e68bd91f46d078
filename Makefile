# Thin wrapper: install the Debian packages the build needs, configure, build, run the demo or the tests.
BUILD ?= build
JOBS ?= $(shell nproc)
DEBIAN_PACKAGES = cmake make g++ pkg-config libtbb-dev libeigen3-dev libvtk9-dev libtomlplusplus-dev \
  libcli11-dev libspdlog-dev libfmt-dev nlohmann-json3-dev libgtest-dev libgmock-dev libbenchmark-dev \
  libgmsh-dev libmetis-dev python3-matplotlib

.PHONY: deps build demo test bench clean

deps:
	@missing=""; for p in $(DEBIAN_PACKAGES); do \
	  dpkg-query -W -f='$${Status}' $$p 2>/dev/null | grep -q 'install ok installed' || missing="$$missing $$p"; \
	done; \
	if [ -n "$$missing" ]; then \
	  sudo=""; [ "$$(id -u)" -eq 0 ] || sudo=sudo; \
	  echo "installing:$$missing"; \
	  $$sudo apt-get update && DEBIAN_FRONTEND=noninteractive $$sudo apt-get install -y --no-install-recommends $$missing; \
	fi

build: deps
	cmake -S . -B $(BUILD) -DCMAKE_BUILD_TYPE=Release
	cmake --build $(BUILD) -j $(JOBS)

demo: build
	$(BUILD)/cgdem run cases/demo

test: build
	cd $(BUILD) && ctest --output-on-failure -j $(JOBS) --timeout 900

bench: build
	@ls $(BUILD)/bench

clean:
	rm -rf $(BUILD)
