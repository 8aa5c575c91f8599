cmake_minimum_required(VERSION 3.22)
# C is enabled on purpose: Debian's VTK 9.1 CMake config links VTK::mpi to MPI::MPI_C, which
# find_package(VTK) cannot resolve in a CXX-only project.
project(undex VERSION 0.2.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "" FORCE)
endif()

option(UNDEX_SANITIZE "Build with AddressSanitizer and UBSan" OFF)
option(UNDEX_WITH_RENDER "Build the VTK/OSMesa render library and frames" ON)
option(UNDEX_BUILD_TESTS "Build the test suite" ON)

add_compile_options(-Wall -Wextra)
if(UNDEX_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(OpenMP REQUIRED COMPONENTS CXX)
find_package(fmt REQUIRED)
find_package(spdlog REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(TOMLPP REQUIRED IMPORTED_TARGET tomlplusplus)
find_package(HDF5 REQUIRED COMPONENTS C)
# Domain decomposition across processes: OpenMPI and Zoltan's partitioners (Debian's
# libopenmpi-dev, libtrilinos-zoltan-dev; its CMake targets name the Scotch and zlib libraries,
# hence libptscotch-dev, libscotch-dev, zlib1g-dev). Without mpirun, undex never initialises MPI.
find_package(MPI REQUIRED COMPONENTS C)
find_package(Zoltan CONFIG REQUIRED)
find_path(ZOLTAN_INCLUDE_DIR zoltan.h PATH_SUFFIXES trilinos REQUIRED)

add_subdirectory(src)
if(UNDEX_WITH_RENDER)
  add_subdirectory(render)
endif()
if(UNDEX_WITH_RENDER)
  add_subdirectory(src/app)  # the command renders, so it needs render/
endif()

if(UNDEX_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
