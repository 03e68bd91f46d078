file(GLOB CGDEM_IO_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(cgdem_io STATIC ${CGDEM_IO_SOURCES})
target_include_directories(cgdem_io PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(cgdem_io PUBLIC "$<LINK_LIBRARY:WHOLE_ARCHIVE,cgdem_engine>" cgdem_mesh tomlplusplus::tomlplusplus fmt::fmt spdlog::spdlog
  nlohmann_json::nlohmann_json
  PRIVATE ${VTK_LIBRARIES} cgdem_warnings)

# Effects register themselves from static initialisers in their own files; whole-archive linking keeps
# every one of them although nothing references them by name.
add_library(cgdem_all INTERFACE)
target_link_libraries(cgdem_all INTERFACE
  "$<LINK_LIBRARY:WHOLE_ARCHIVE,cgdem_io>" cgdem_mesh)

add_executable(cgdem cli/main.cpp)
target_link_libraries(cgdem PRIVATE cgdem_all CLI11::CLI11 cgdem_warnings)
set_target_properties(cgdem PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
