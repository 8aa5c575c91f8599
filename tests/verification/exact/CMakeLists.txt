# Exact / reference solutions for the verification tests (Riemann, shock tools, 1D hydrocode).
# Used standalone or through add_subdirectory(exact) from tests/verification.
cmake_minimum_required(VERSION 3.22)

set(UNDEX_EXACT_SRC_ROOT "${CMAKE_CURRENT_SOURCE_DIR}/../../../src")

add_library(undex_exact STATIC riemann.cpp shock.cpp lagrange1d.cpp)
target_include_directories(undex_exact PUBLIC "${CMAKE_CURRENT_SOURCE_DIR}"
                                              "${UNDEX_EXACT_SRC_ROOT}")
target_compile_features(undex_exact PUBLIC cxx_std_20)
target_compile_options(undex_exact PRIVATE -Wall -Wextra)

# Prints the measured reference numbers (CJ state, interface pressures, 1D convergence table).
add_executable(exact_report exact_report.cpp)
target_link_libraries(exact_report PRIVATE undex_exact)
target_compile_options(exact_report PRIVATE -Wall -Wextra)

if(NOT TARGET GTest::gtest_main)
  find_package(GTest REQUIRED)
endif()
include(GoogleTest)
add_executable(test_exact test_exact.cpp)
target_link_libraries(test_exact PRIVATE undex_exact GTest::gtest_main)
target_compile_options(test_exact PRIVATE -Wall -Wextra)
gtest_discover_tests(test_exact PROPERTIES LABELS unit DISCOVERY_TIMEOUT 60)
