file(GLOB UNDEX_UNIT_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
add_executable(undex_unit_tests ${UNDEX_UNIT_TESTS})
target_link_libraries(undex_unit_tests PRIVATE undex_verification GTest::gtest_main)
target_compile_definitions(undex_unit_tests PRIVATE UNDEX_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(undex_unit_tests PROPERTIES LABELS unit DISCOVERY_TIMEOUT 60)
# app/run_results (how `undex report` reads runs back) has no library of its own: built in here.
target_sources(undex_unit_tests PRIVATE ${PROJECT_SOURCE_DIR}/src/app/run_results.cpp)
