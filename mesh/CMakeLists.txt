file(GLOB CGDEM_MESH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(cgdem_mesh STATIC ${CGDEM_MESH_SOURCES})
target_include_directories(cgdem_mesh PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(cgdem_mesh PUBLIC Eigen3::Eigen TBB::tbb fmt::fmt PRIVATE GMSH::GMSH METIS::METIS cgdem_warnings)
