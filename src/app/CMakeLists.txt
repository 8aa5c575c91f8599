add_executable(undex main.cpp run_case.cpp report.cpp analysis_output.cpp)
target_include_directories(undex PRIVATE ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(undex PRIVATE undex_solver undex_render fmt::fmt)
