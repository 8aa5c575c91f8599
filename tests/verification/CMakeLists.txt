# Verification against exact and published results: the problems themselves live in
# src/verification (undex_verification), which `undex study` runs too.
file(GLOB UNDEX_VERIF_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
if(UNDEX_VERIF_TESTS)
  add_executable(undex_verification_tests ${UNDEX_VERIF_TESTS})
  target_link_libraries(undex_verification_tests PRIVATE undex_verification GTest::gtest_main)
  target_compile_definitions(undex_verification_tests PRIVATE UNDEX_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  # TIMEOUT: the longest (the 51.2 kg sphere at dx 2.5 mm) runs 14 min alone on 2 cores and about
  # twice that beside the Taylor bar under `ctest -j 2`; an hour keeps ctest's default 1500 s
  # from cutting it off on a slower machine.
  gtest_discover_tests(undex_verification_tests PROPERTIES LABELS verification TIMEOUT 3600
    DISCOVERY_TIMEOUT 60)
endif()
