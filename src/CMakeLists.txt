# undex_solver: the physics and everything that knows nothing of VTK (core, materials, geometry,
# sph, case, analysis, io).
file(GLOB_RECURSE UNDEX_SOLVER_SOURCES CONFIGURE_DEPENDS
  ${CMAKE_CURRENT_SOURCE_DIR}/core/*.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/materials/*.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/geometry/*.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/sph/*.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/case/*.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/analysis/*.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/io/*.cpp)
add_library(undex_solver STATIC ${UNDEX_SOLVER_SOURCES})
target_include_directories(undex_solver PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(undex_solver PUBLIC Eigen3::Eigen OpenMP::OpenMP_CXX fmt::fmt spdlog::spdlog
  PkgConfig::TOMLPP ${HDF5_C_LIBRARIES})
target_include_directories(undex_solver PUBLIC ${HDF5_C_INCLUDE_DIRS})
target_compile_definitions(undex_solver PUBLIC UNDEX_VERSION="${PROJECT_VERSION}")
