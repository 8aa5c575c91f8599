add_executable(undex main.cpp run_case.cpp bench.cpp report.cpp analysis_output.cpp analyse.cpp
  run_results.cpp damage_study.cpp axisymmetric_study.cpp
  study.cpp)
target_include_directories(undex PRIVATE ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(undex PRIVATE undex_solver undex_verification undex_render fmt::fmt)
# `undex bench` finds cases/single_hull.toml of the source tree by default.
target_compile_definitions(undex PRIVATE UNDEX_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# `undex bench --ranks` starts the MPI launcher found at configure time.
target_compile_definitions(undex PRIVATE UNDEX_MPIEXEC="${MPIEXEC_EXECUTABLE}")
