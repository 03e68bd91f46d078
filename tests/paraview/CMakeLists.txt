# The real-client check (make paraview-test): cgdem's own values for tests/paraview/check_case.py.
add_executable(paraview_reference paraview_reference.cpp)
target_link_libraries(paraview_reference PRIVATE cgdem_all nlohmann_json::nlohmann_json cgdem_warnings)
