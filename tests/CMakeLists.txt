include(GoogleTest)
# One executable per test file (tests/<family>/<name>.cpp -> <family>_<name>), so adding a test needs no
# edit here and one broken file does not stop the others from building.
# CGDEM_TEST_FAMILIES narrows the build to some families (the sanitizer builds take unit and stability).
set(CGDEM_TEST_FAMILIES "unit;verification;stability;input" CACHE STRING "Test families to build")
foreach(family ${CGDEM_TEST_FAMILIES})
  if(NOT family MATCHES "^(unit|verification|stability|input)$")
    message(FATAL_ERROR "CGDEM_TEST_FAMILIES: unknown family '${family}' (expected unit, verification, stability or input)")
  endif()
  file(GLOB _sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${family}/*.cpp)
  foreach(src ${_sources})
    get_filename_component(name ${src} NAME_WE)
    set(target ${family}_${name})
    add_executable(${target} ${src})
    target_include_directories(${target} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
    target_link_libraries(${target} PRIVATE cgdem_all GTest::gtest_main GTest::gmock
      ${VTK_LIBRARIES} cgdem_warnings)
    target_compile_definitions(${target} PRIVATE
      CGDEM_SOURCE_DIR="${PROJECT_SOURCE_DIR}" CGDEM_BINARY="$<TARGET_FILE:cgdem>"
      CGDEM_TEST_TMP="${CMAKE_CURRENT_BINARY_DIR}/tmp/${target}")
    add_dependencies(${target} cgdem)
    gtest_discover_tests(${target} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS ${family})
  endforeach()
endforeach()
if("unit" IN_LIST CGDEM_TEST_FAMILIES)
  add_subdirectory(paraview)
endif()
if(CGDEM_BUILD_BENCH)
  add_subdirectory(bench)
endif()
