file(GLOB CGDEM_IO_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(cgdem_io STATIC ${CGDEM_IO_SOURCES})
target_include_directories(cgdem_io PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(cgdem_io PUBLIC cgdem_engine cgdem_mesh tomlplusplus::tomlplusplus fmt::fmt spdlog::spdlog
  nlohmann_json::nlohmann_json
  PRIVATE ${VTK_LIBRARIES} cgdem_warnings)

add_executable(cgdem cli/main.cpp)
target_link_libraries(cgdem PRIVATE cgdem_io CLI11::CLI11 cgdem_warnings)
set_target_properties(cgdem PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
