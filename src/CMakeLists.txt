# undex_solver: the physics and everything that knows nothing of VTK (core, materials, geometry,
# sph, case, analysis, io).
file(GLOB_RECURSE UNDEX_SOLVER_SOURCES CONFIGURE_DEPENDS
  ${CMAKE_CURRENT_SOURCE_DIR}/core/*.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/materials/*.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/geometry/*.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/sph/*.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/case/*.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/analysis/*.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/io/*.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/parallel/*.cpp)
add_library(undex_solver STATIC ${UNDEX_SOLVER_SOURCES})
target_include_directories(undex_solver PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(undex_solver PUBLIC Eigen3::Eigen OpenMP::OpenMP_CXX fmt::fmt spdlog::spdlog
  PkgConfig::TOMLPP ${HDF5_C_LIBRARIES} MPI::MPI_C trilinos_zoltan)
target_include_directories(undex_solver PUBLIC ${HDF5_C_INCLUDE_DIRS})
target_include_directories(undex_solver PRIVATE ${ZOLTAN_INCLUDE_DIR})
target_compile_definitions(undex_solver PUBLIC UNDEX_VERSION="${PROJECT_VERSION}")
# MPI's C interface only: OpenMPI's mpi.h would otherwise pull in the removed C++ bindings.
target_compile_definitions(undex_solver PUBLIC OMPI_SKIP_MPICXX=1 MPICH_SKIP_MPICXX=1)

# The batched pair loop is compiled for three instruction sets (target_clones, sph/pair_batch.hpp)
# and must round like the scalar loop: no fused multiply–add, no errno from sqrt (which would keep
# it out of the vector units).
set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/sph/pair_batch.cpp PROPERTIES
  COMPILE_OPTIONS "-ffp-contract=off;-fno-math-errno;-fno-trapping-math")
set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/sph/pair_rates.cpp PROPERTIES
  COMPILE_OPTIONS "-ffp-contract=off")

# undex_verification: exact and reference solutions (Riemann solver, shock and CJ tools, a 1D
# Lagrangian hydrocode) and the verification problems as functions of resolution and method.
# `undex study` runs them; the verification tests check the solver with them.
add_library(undex_verification STATIC
  verification/problems.cpp
  verification/spherical_charge.cpp
  verification/exact/riemann.cpp
  verification/exact/shock.cpp
  verification/exact/lagrange1d.cpp
  verification/exact/sedov.cpp)
target_link_libraries(undex_verification PUBLIC undex_solver)

# Prints the measured reference numbers (CJ state, interface pressures, 1D convergence table).
add_executable(exact_report verification/exact/exact_report.cpp)
target_link_libraries(exact_report PRIVATE undex_verification)
