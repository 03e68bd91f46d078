cmake_minimum_required(VERSION 3.20)
project(cgdem VERSION 0.1.0 LANGUAGES CXX)

# cgdem: CFD coupled with coarse-grained DEM for gas-solid fluidized beds.
# Layout and dependency direction (io -> engine -> mesh) follow the design notes in README.md.

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
list(APPEND CMAKE_MODULE_PATH "${CMAKE_CURRENT_SOURCE_DIR}/cmake")

option(CGDEM_BUILD_TESTS "Build the test suite" ON)
option(CGDEM_BUILD_BENCH "Build the benchmarks in tests/bench" ON)
option(CGDEM_SANITIZE "Build with AddressSanitizer and UBSan" OFF)
option(CGDEM_SANITIZE_THREAD "Build with ThreadSanitizer (needs a oneTBB built with it: make tsan)" OFF)
option(CGDEM_FUZZ "Build the libFuzzer targets in tests/fuzz (clang; every library instrumented)" OFF)

if(CGDEM_SANITIZE AND CGDEM_SANITIZE_THREAD)
  message(FATAL_ERROR "CGDEM_SANITIZE and CGDEM_SANITIZE_THREAD cannot be combined (ASan and TSan exclude each other)")
endif()

find_package(TBB REQUIRED)
if(CGDEM_SANITIZE_THREAD)
  # oneTBB hands tasks between threads inside libtbb.so; an uninstrumented libtbb hides those hand-offs
  # from TSan, which then reports every task's first access as a race. `make tsan` builds the Debian
  # source of the installed libtbb-dev with -fsanitize=thread and passes its TBB_DIR.
  get_target_property(_cgdem_tbb_location TBB::tbb LOCATION)
  if(_cgdem_tbb_location MATCHES "^/usr/")
    message(FATAL_ERROR "CGDEM_SANITIZE_THREAD needs a oneTBB built with -fsanitize=thread, found the system "
                        "${_cgdem_tbb_location}: run `make tsan`, or pass -DTBB_DIR=<tsan oneTBB>/lib/cmake/TBB")
  endif()
endif()
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(VTK 9 REQUIRED COMPONENTS CommonCore CommonDataModel CommonMisc IOXML IOXMLParser FiltersVerdict)
find_package(tomlplusplus REQUIRED)
find_package(CLI11 REQUIRED)
find_package(fmt REQUIRED)
find_package(spdlog REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(GMSH REQUIRED)
find_package(METIS REQUIRED)

add_library(cgdem_warnings INTERFACE)
target_compile_options(cgdem_warnings INTERFACE -Wall -Wextra)
if(CGDEM_SANITIZE)
  target_compile_options(cgdem_warnings INTERFACE -fsanitize=address,undefined -fno-omit-frame-pointer)
  target_link_options(cgdem_warnings INTERFACE -fsanitize=address,undefined)
endif()
if(CGDEM_SANITIZE_THREAD)
  target_compile_options(cgdem_warnings INTERFACE -fsanitize=thread -fno-omit-frame-pointer)
  target_link_options(cgdem_warnings INTERFACE -fsanitize=thread)
endif()

if(CGDEM_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "CGDEM_FUZZ needs clang (libFuzzer): configure with -DCMAKE_CXX_COMPILER=clang++")
  endif()
  # Coverage feedback and the sanitizers in every library the targets reach; UBSan findings abort, so the
  # fuzzer keeps the input. vptr checks are off: TBB, gmsh and VTK are gcc-built and lack clang's type info.
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize=vptr -fno-sanitize-recover=all
                      -fno-omit-frame-pointer -g)
  add_link_options(-fsanitize=address,undefined -fno-sanitize=vptr)
endif()

add_subdirectory(mesh)
add_subdirectory(engine)
add_subdirectory(io)

if(CGDEM_FUZZ)
  add_subdirectory(tests/fuzz)
endif()

if(CGDEM_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
endif()
