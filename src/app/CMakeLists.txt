add_executable(undex main.cpp)
target_link_libraries(undex PRIVATE undex_solver)
