# Stand-alone development build of render/ and tests/regression/ while the top-level project is
# being written:  cmake -S render/standalone -B build/render-dev -G Ninja && cmake --build build/render-dev
cmake_minimum_required(VERSION 3.22)
# C is needed: Debian's VTK 9.1 config pulls in MPI::MPI_C.
project(undex_render_dev C CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "" FORCE)
endif()
add_compile_options(-Wall -Wextra)
find_package(fmt REQUIRED)
enable_testing()
add_subdirectory(.. render)
add_subdirectory(../../tests/regression regression)

# Sample figures for people to look at (development only).
add_executable(render_samples render_samples.cpp)
target_link_libraries(render_samples PRIVATE undex_render)
