file(GLOB_RECURSE CGDEM_ENGINE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(cgdem_engine STATIC ${CGDEM_ENGINE_SOURCES})
target_include_directories(cgdem_engine PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(cgdem_engine PUBLIC cgdem_mesh Eigen3::Eigen TBB::tbb fmt::fmt PRIVATE cgdem_warnings)
