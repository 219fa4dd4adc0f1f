cmake_minimum_required(VERSION 3.22)
project(pdcgm VERSION 0.1.0 LANGUAGES CXX C)

# Release by default: the solver is useless at -O0.
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(PDCGM_BUILD_TESTS "Build the test suite" ON)
option(PDCGM_BUILD_BENCH "Build the Google Benchmark harness" ON)
option(PDCGM_NATIVE "Compile for the host CPU (-march=native)" ON)

# Real CT-scanned particles shipped with the project (data/particles/nist-ma111, MIT licence /
# public domain, see its README): tests, benchmarks and PARTICLES=nist pipelines read them.
set(_nist_default "${CMAKE_SOURCE_DIR}/data/particles/nist-ma111")
set(PDCGM_NIST_DIR "${_nist_default}" CACHE PATH "NIST MA111 particle folder (tests skip when empty)")

find_package(OpenMP REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(CGAL REQUIRED)
find_package(assimp REQUIRED)
find_package(embree 3 REQUIRED)
find_package(HDF5 REQUIRED COMPONENTS C)
find_package(CLI11 REQUIRED)

add_compile_options(-Wall -Wextra -Wno-unused-parameter)
if(PDCGM_NATIVE)
  add_compile_options(-march=native)
endif()

include(GNUInstallDirs)
add_subdirectory(libgeom)
add_subdirectory(libpd)
add_subdirectory(tools)

if(PDCGM_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
endif()
if(PDCGM_BUILD_BENCH)
  find_package(benchmark REQUIRED)
  add_subdirectory(bench)
endif()
