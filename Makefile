# Thin wrapper: install the Debian packages the build needs, configure, build, run the demo or the tests.
BUILD ?= build
JOBS ?= $(shell nproc)
DEBIAN_PACKAGES = cmake make g++ pkg-config libtbb-dev libeigen3-dev libvtk9-dev libtomlplusplus-dev \
  libcli11-dev libspdlog-dev libfmt-dev nlohmann-json3-dev libgtest-dev libgmock-dev libbenchmark-dev \
  libgmsh-dev libmetis-dev python3-matplotlib clang libclang-rt-dev

FUZZ_BUILD ?= build-fuzz
FUZZ_SECONDS ?= 60
FUZZ_TARGETS = config msh checkpoint

SANITIZE_BUILD ?= build-asan

.PHONY: deps build demo test bench fuzz sanitize clean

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

# libFuzzer + ASan/UBSan on the config reader, the .msh path and the checkpoint reader: FUZZ_SECONDS per
# target (0: replay the corpus once), starting from the committed seeds (tests/fuzz/corpus/<target>, read
# only); new inputs go to
# $(FUZZ_BUILD)/corpus/<target>, crashes to $(FUZZ_BUILD)/crash-* (turn each into a test in tests/input).
# gmsh 4.8 leaks the elements it had read when it fails on a .msh 2.2 file (GModel::_readMSH2), so leak
# checking is off for the .msh target only.
fuzz: deps
	cmake -S . -B $(FUZZ_BUILD) -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_COMPILER=clang++ -DCGDEM_FUZZ=ON \
	  -DCGDEM_BUILD_TESTS=OFF -DCGDEM_BUILD_BENCH=OFF
	cmake --build $(FUZZ_BUILD) -j $(JOBS) --target $(addprefix fuzz_,$(FUZZ_TARGETS))
	@for t in $(FUZZ_TARGETS); do \
	  mkdir -p $(FUZZ_BUILD)/corpus/$$t; \
	  leaks=1; [ $$t = msh ] && leaks=0; \
	  echo "fuzz_$$t: $(FUZZ_SECONDS) s"; \
	  ASAN_OPTIONS=detect_leaks=$$leaks UBSAN_OPTIONS=print_stacktrace=1 \
	    $(FUZZ_BUILD)/tests/fuzz/fuzz_$$t $(if $(filter 0,$(FUZZ_SECONDS)),-runs=0,-max_total_time=$(FUZZ_SECONDS)) \
	    -timeout=20 -rss_limit_mb=4096 \
	    -artifact_prefix=$(FUZZ_BUILD)/ -print_final_stats=1 $(FUZZ_BUILD)/corpus/$$t tests/fuzz/corpus/$$t || exit 1; \
	done

# AddressSanitizer + UBSan build of the solver and its tests; runs the unit and stability families (the
# verification and input families are the same code paths at longer run times). Findings abort the test.
# tests/sanitize/*.supp silence third-party findings only (gmsh's mesher leaks, a oneTBB header's vptr
# downcast), each with its reason; cgdem's own code is never suppressed.
sanitize: deps
	cmake -S . -B $(SANITIZE_BUILD) -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCGDEM_SANITIZE=ON -DCGDEM_BUILD_BENCH=OFF
	cmake --build $(SANITIZE_BUILD) -j $(JOBS)
	cd $(SANITIZE_BUILD) && ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 \
	  LSAN_OPTIONS=suppressions=$(CURDIR)/tests/sanitize/lsan.supp:print_suppressions=0 \
	  UBSAN_OPTIONS=suppressions=$(CURDIR)/tests/sanitize/ubsan.supp:print_stacktrace=1:halt_on_error=1 \
	  ctest --output-on-failure -j $(JOBS) --timeout 1800 -L 'unit|stability'

bench: build
	@ls $(BUILD)/bench

clean:
	rm -rf $(BUILD)
