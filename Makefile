# Thin wrapper: install the Debian packages the build needs, configure, build, run the demo or the tests.
BUILD ?= build
JOBS ?= $(shell nproc)
DEBIAN_PACKAGES = cmake make g++ pkg-config libtbb-dev libeigen3-dev libvtk9-dev libtomlplusplus-dev \
  libcli11-dev libspdlog-dev libfmt-dev nlohmann-json3-dev libgtest-dev libgmock-dev libbenchmark-dev \
  libgmsh-dev libmetis-dev python3-matplotlib clang libclang-rt-dev debootstrap

# Brought to the archive's current version whenever packages are installed: VTK's XML reader depends on
# expat's behaviour, and the read-back tests must see the expat a current Debian 12 has (2.5.0-1+deb12u2
# and later defer reparsing of large tokens), not an older image's.
CURRENT_PACKAGES = libexpat1

# One clang build with ASan + UBSan in every cgdem library serves both the fuzz targets and the sanitized
# unit and stability tests (libFuzzer's coverage instrumentation does not change what the tests run).
SANITIZE_BUILD ?= build-sanitize
FUZZ_SECONDS ?= 60
FUZZ_SEED ?= 1
FUZZ_TARGETS = config msh checkpoint
SANITIZE_CONFIGURE = cmake -S . -B $(SANITIZE_BUILD) -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_COMPILER=clang++ \
  -DCGDEM_FUZZ=ON -DCGDEM_BUILD_TESTS=ON -DCGDEM_TEST_FAMILIES='unit;stability' -DCGDEM_BUILD_BENCH=OFF
TSAN_BUILD ?= build-tsan

.PHONY: deps build demo test bench fuzz sanitize tsan paraview-roots paraview-test clean

deps:
	@missing=""; for p in $(DEBIAN_PACKAGES); do \
	  dpkg-query -W -f='$${Status}' $$p 2>/dev/null | grep -q 'install ok installed' || missing="$$missing $$p"; \
	done; \
	if [ -n "$$missing" ]; then \
	  sudo=""; [ "$$(id -u)" -eq 0 ] || sudo=sudo; \
	  echo "installing:$$missing"; \
	  $$sudo apt-get update && DEBIAN_FRONTEND=noninteractive $$sudo apt-get install -y --no-install-recommends $$missing $(CURRENT_PACKAGES); \
	fi

build: deps
	cmake -S . -B $(BUILD) -DCMAKE_BUILD_TYPE=Release
	cmake --build $(BUILD) -j $(JOBS)

demo: build
	$(BUILD)/cgdem run cases/demo

test: build
	cd $(BUILD) && ctest --output-on-failure -j $(JOBS) --timeout 900

# libFuzzer + ASan/UBSan on the config reader, the .msh path and the checkpoint reader: FUZZ_SECONDS per
# target (0: replay the corpus once) from the random seed FUZZ_SEED (fixed, yet the inputs a timed run reaches
# differ from machine to machine: a finding in CI need not recur locally with the same seed), starting from the committed seeds (tests/fuzz/corpus/<target>, read only); new inputs go
# to $(SANITIZE_BUILD)/corpus/<target>, crashes to $(SANITIZE_BUILD)/crash-* (turn each into a test in
# tests/input).
# gmsh reads in a child process (mesh/ChildProcess.hpp): its crashes and leaks on corrupt files end there,
# and leak checking covers cgdem's own code in all three targets.
fuzz: deps
	$(SANITIZE_CONFIGURE)
	cmake --build $(SANITIZE_BUILD) -j $(JOBS) --target $(addprefix fuzz_,$(FUZZ_TARGETS))
	@for t in $(FUZZ_TARGETS); do \
	  mkdir -p $(SANITIZE_BUILD)/corpus/$$t; \
	  echo "fuzz_$$t: $(FUZZ_SECONDS) s"; \
	  ASAN_OPTIONS=detect_leaks=1 UBSAN_OPTIONS=print_stacktrace=1 \
	    $(SANITIZE_BUILD)/tests/fuzz/fuzz_$$t $(if $(filter 0,$(FUZZ_SECONDS)),-runs=0,-max_total_time=$(FUZZ_SECONDS)) \
	    -seed=$(FUZZ_SEED) -timeout=20 -rss_limit_mb=4096 \
	    -artifact_prefix=$(SANITIZE_BUILD)/ -print_final_stats=1 $(SANITIZE_BUILD)/corpus/$$t tests/fuzz/corpus/$$t || exit 1; \
	done

# AddressSanitizer + UBSan build of the solver and its tests (the clang build of the fuzz targets); runs
# the unit and stability families (the verification and input families are the same code paths at longer
# run times). Findings abort the test. tests/sanitize/*.supp silence third-party findings only (gmsh's
# mesher leaks, a oneTBB header's vptr downcast), each with its reason; cgdem's own code is never
# suppressed. (CGDEM_SANITIZE=ON gives the same sanitizers in a gcc build.)
# The psri column on its 11 mm mesh (95 550 cells) takes over ten minutes under ASan; it runs in `make test`.
# So does the skewed gas column (550 s for its 400 steps under ASan); the skewed-face path it guards runs
# under ASan in BadCellShapes (the triangulated prism floors hold skewness vectors).
SANITIZE_EXCLUDE = PsriFineMesh|GasSkewedColumn
sanitize: deps
	$(SANITIZE_CONFIGURE)
	cmake --build $(SANITIZE_BUILD) -j $(JOBS)
	cd $(SANITIZE_BUILD) && ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 \
	  LSAN_OPTIONS=suppressions=$(CURDIR)/tests/sanitize/lsan.supp:print_suppressions=0 \
	  UBSAN_OPTIONS=suppressions=$(CURDIR)/tests/sanitize/ubsan.supp:print_stacktrace=1:halt_on_error=1 \
	  ctest --output-on-failure -j $(JOBS) --timeout 1800 -L 'unit|stability' -E '$(SANITIZE_EXCLUDE)'

# ThreadSanitizer build of the solver and its unit tests and short stability cases (the task graph's
# concurrent branches, the parallel loops and their reductions). TSan only sees oneTBB's task hand-offs if libtbb
# itself is instrumented, so this target fetches the Debian source of the installed libtbb-dev (same
# version, so headers and library agree; a private apt list, the system's sources are not touched) and
# builds it with -fsanitize=thread into $(TSAN_BUILD)/onetbb. tests/sanitize/tsan.supp holds third-party
# suppressions only. Findings abort the test.
# TSan multiplies the run time of a gas solve or a contact pass by about 100 (every access is checked), so
# the stability family runs in part: the cases below took under a minute each under TSan; the longer ones
# (the fine powder, the stretched tetrahedra, the 11 mm psri column, the jet, ...) run under ASan, and the
# same graph, solver and contact code runs under TSan in these and in the unit tests.
TSAN_STABILITY = DemHardCases|CoupledHardCases\.(ZeroParcels|ParcelAsLargeAsTheTetCell|ParcelTwiceTheTetCell|ParcelsMovingMoreThanOneCellPerGasStep)|DemCurvedColumn\.FillStartsEveryParcelClearOfTheWalls
TBB_VERSION = $(shell dpkg-query -W -f='$${Version}' libtbb-dev 2>/dev/null)
TSAN_APT = -o Dir::Etc::SourceList=/dev/null -o Dir::Etc::SourceParts=$(CURDIR)/$(TSAN_BUILD)/apt/sources \
  -o Dir::State::Lists=$(CURDIR)/$(TSAN_BUILD)/apt/lists
tsan: deps
	@dpkg-query -W -f='$${Status}' dpkg-dev 2>/dev/null | grep -q 'install ok installed' || { \
	  sudo=""; [ "$$(id -u)" -eq 0 ] || sudo=sudo; \
	  DEBIAN_FRONTEND=noninteractive $$sudo apt-get install -y --no-install-recommends dpkg-dev; }
	@if [ ! -f $(TSAN_BUILD)/onetbb/lib/cmake/TBB/TBBConfig.cmake ]; then \
	  set -e; rm -rf $(TSAN_BUILD)/apt $(TSAN_BUILD)/onetbb-src; \
	  mkdir -p $(TSAN_BUILD)/apt/sources $(TSAN_BUILD)/apt/lists/partial $(TSAN_BUILD)/onetbb-src; \
	  for f in /etc/apt/sources.list.d/*.sources; do \
	    [ -f $$f ] && sed 's/^Types: deb$$/Types: deb-src/' $$f > $(TSAN_BUILD)/apt/sources/$$(basename $$f); \
	  done; \
	  [ -f /etc/apt/sources.list ] && sed -n 's/^deb /deb-src /p' /etc/apt/sources.list \
	    > $(TSAN_BUILD)/apt/sources/system.list; \
	  echo "oneTBB $(TBB_VERSION) from the Debian source"; \
	  apt-get $(TSAN_APT) update; \
	  cd $(TSAN_BUILD)/onetbb-src && apt-get $(TSAN_APT) source onetbb=$(TBB_VERSION) && cd $(CURDIR); \
	  src=$$(find $(TSAN_BUILD)/onetbb-src -mindepth 1 -maxdepth 1 -type d | head -n 1); \
	  cmake -S $$src -B $(TSAN_BUILD)/onetbb-build -DCMAKE_BUILD_TYPE=RelWithDebInfo -DTBB_SANITIZE=thread \
	    -DTBB_TEST=OFF -DTBBMALLOC_BUILD=OFF -DTBB_STRICT=OFF -DCMAKE_INSTALL_PREFIX=$(CURDIR)/$(TSAN_BUILD)/onetbb; \
	  cmake --build $(TSAN_BUILD)/onetbb-build -j $(JOBS); \
	  cmake --install $(TSAN_BUILD)/onetbb-build; \
	fi
	cmake -S . -B $(TSAN_BUILD) -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_FLAGS_RELWITHDEBINFO='-O2 -g1 -DNDEBUG' \
	  -DCGDEM_SANITIZE_THREAD=ON -DCGDEM_BUILD_BENCH=OFF -DCGDEM_TEST_FAMILIES='unit;stability' \
	  -DTBB_DIR=$(CURDIR)/$(TSAN_BUILD)/onetbb/lib/cmake/TBB
	cmake --build $(TSAN_BUILD) -j $(JOBS)
	cd $(TSAN_BUILD) && export TSAN_OPTIONS=suppressions=$(CURDIR)/tests/sanitize/tsan.supp:halt_on_error=1:second_deadlock_stack=1 && \
	  ctest --output-on-failure -j $(JOBS) --timeout 1800 -L unit && \
	  ctest --output-on-failure -j $(JOBS) --timeout 1800 -L stability -R '$(TSAN_STABILITY)'

# The real-client check of the VTK output (tests/paraview/): ParaView as Debian ships it (5.11 in bookworm,
# 5.13 in trixie) opens the demo's case.pvd at every time step and a mesh.vtu, and reads back exactly
# cgdem's own values; files in the raw appended layout (output.vtk_encoding = "appended") must be refused
# by 5.11 on Debian 12's current expat and open in 5.13. Debian's paraview cannot share a system with
# libvtk9-dev, so each lives in its own Debian root made by debootstrap (as root; about 3 GB and 4-5 min of
# downloads each), cached in PARAVIEW_ROOTS between runs. CI makes the roots while `make test` runs.
PARAVIEW_ROOTS ?= /var/tmp/cgdem-paraview
paraview-roots:
	tests/paraview/paraview_root.sh bookworm $(PARAVIEW_ROOTS)/bookworm
	tests/paraview/paraview_root.sh trixie $(PARAVIEW_ROOTS)/trixie

paraview-test: build paraview-roots
	tests/paraview/check_paraview.sh $(BUILD) $(PARAVIEW_ROOTS)/bookworm=refused $(PARAVIEW_ROOTS)/trixie=opens

bench: build
	@ls $(BUILD)/bench

clean:
	rm -rf $(BUILD)
