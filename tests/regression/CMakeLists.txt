# Regression tests of render/: VTK XML series round trip, offscreen rendering without X, and
# image hashes of deterministic synthetic frames. Label: regression.
#
# Refreshing the stored hashes on purpose (after an intended change of the figures):
#   UNDEX_UPDATE_HASHES=1 ctest -R RenderHashes      (or run render_hash_test directly)
# rewrites tests/regression/hashes/render_hashes.txt and keeps the accepted images under
# <build>/tests/regression/reference/ so later mismatches on this machine come with a diff image.
if(NOT TARGET undex_render)
  message(STATUS "tests/regression skipped: undex_render is not built (UNDEX_WITH_RENDER=OFF)")
  return()
endif()
find_package(GTest REQUIRED)
include(GoogleTest)

set(UNDEX_REGRESSION_OUT "${CMAKE_CURRENT_BINARY_DIR}/output")

function(undex_regression_test name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE undex_render GTest::gtest_main)
  target_include_directories(${name} PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}")
  target_compile_definitions(${name} PRIVATE
    UNDEX_TEST_OUTPUT_DIR="${UNDEX_REGRESSION_OUT}"
    UNDEX_SAMPLES_DIR="${CMAKE_BINARY_DIR}/samples"
    UNDEX_HASH_FILE="${CMAKE_CURRENT_SOURCE_DIR}/hashes/render_hashes.txt"
    UNDEX_REFERENCE_DIR="${CMAKE_CURRENT_BINARY_DIR}/reference")
  # 300 s: the coarse free field (the longest, about 60 s alone) took over 120 s on this 2-core
  # machine while other builds ran; a hang is still caught.
  gtest_discover_tests(${name}
    PROPERTIES LABELS regression TIMEOUT 300
    DISCOVERY_TIMEOUT 60)
endfunction()

undex_regression_test(vtp_series_test vtp_series_test.cpp)
undex_regression_test(offscreen_render_test offscreen_render_test.cpp)
undex_regression_test(render_hash_test render_hash_test.cpp)
undex_regression_test(render_series_test render_series_test.cpp)
undex_regression_test(solver_scene_hash_test solver_scene_hash_test.cpp)
target_link_libraries(solver_scene_hash_test PRIVATE undex_solver)

# Checkpoint/restart and fault handling of the `undex` executable itself.
if(TARGET undex)
  undex_regression_test(restart_test restart_test.cpp)
  add_dependencies(restart_test undex)
  target_compile_definitions(restart_test PRIVATE UNDEX_EXE="$<TARGET_FILE:undex>"
    UNDEX_RESTART_CASES="${CMAKE_CURRENT_SOURCE_DIR}/cases")
  # Case names that are paths, --overwrite of folders that hold no run, scenes at rest.
  undex_regression_test(user_input_test user_input_test.cpp)
  add_dependencies(user_input_test undex)
  target_compile_definitions(user_input_test PRIVATE UNDEX_EXE="$<TARGET_FILE:undex>")
endif()
# What `undex run` writes besides the state: probe sampling, the revolved r–z series, plate metrics.
undex_regression_test(run_outputs_test run_outputs_test.cpp)
target_link_libraries(run_outputs_test PRIVATE undex_solver)
target_compile_definitions(run_outputs_test PRIVATE UNDEX_EXE="$<TARGET_FILE:undex>"
  UNDEX_RESTART_CASES="${CMAKE_CURRENT_SOURCE_DIR}/cases" UNDEX_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(run_outputs_test undex)
# End to end: `undex run` and `undex report` on tiny cases (src/analysis, src/app/report.cpp).
undex_regression_test(analysis_smoke_test analysis_smoke_test.cpp)
target_compile_definitions(analysis_smoke_test PRIVATE UNDEX_EXE="$<TARGET_FILE:undex>"
  UNDEX_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(analysis_smoke_test undex)
# The seven paper scenes at coarse resolution, end to end (cases/*.toml).
undex_regression_test(paper_scenes_smoke_test paper_scenes_smoke_test.cpp)
target_compile_definitions(paper_scenes_smoke_test PRIVATE UNDEX_EXE="$<TARGET_FILE:undex>"
  UNDEX_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(paper_scenes_smoke_test undex)
# `undex study` (it runs the verification problems of src/verification).
undex_regression_test(study_smoke_test study_smoke_test.cpp)
target_compile_definitions(study_smoke_test PRIVATE UNDEX_EXE="$<TARGET_FILE:undex>"
  UNDEX_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(study_smoke_test undex)
# `mpirun -np N undex run` end to end: against one process, signal and resume, other rank counts.
undex_regression_test(mpi_run_test mpi_run_test.cpp)
target_link_libraries(mpi_run_test PRIVATE undex_solver)
target_compile_definitions(mpi_run_test PRIVATE UNDEX_EXE="$<TARGET_FILE:undex>"
  UNDEX_MPIEXEC="${MPIEXEC_EXECUTABLE}" UNDEX_RESTART_CASES="${CMAKE_CURRENT_SOURCE_DIR}/cases")
add_dependencies(mpi_run_test undex)
