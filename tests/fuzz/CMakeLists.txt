# libFuzzer targets (CGDEM_FUZZ=ON, clang only): each links the instrumented libraries and the fuzzer's
# main. `make fuzz` builds them in their own build folder and runs each for FUZZ_SECONDS on a copy of its
# seed corpus (tests/fuzz/corpus/<target>).
foreach(target fuzz_config fuzz_msh fuzz_checkpoint)
  add_executable(${target} ${target}.cpp)
  target_link_libraries(${target} PRIVATE cgdem_all ${VTK_LIBRARIES})
  target_link_options(${target} PRIVATE -fsanitize=fuzzer)
endforeach()
