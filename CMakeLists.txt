cmake_minimum_required(VERSION 3.20)
project(mmps VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

option(MMPS_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
if(MMPS_SANITIZE)
  # Undefined behaviour aborts (no recovery), so that a finding fails its test.
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()

# libFuzzer builds (bench/fuzz.sh, clang only): the library is instrumented, the targets link the fuzzer.
option(MMPS_FUZZ "Build the libFuzzer targets of tests/fuzz (clang)" OFF)
if(MMPS_FUZZ)
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(OpenMP REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
find_package(VTK REQUIRED COMPONENTS CommonCore CommonDataModel IOXML FiltersCore FiltersGeneral)
find_package(Catch2 REQUIRED)

# SuiteSparse 5.x ships no CMake config: CHOLMOD and the libraries it needs.
find_path(CHOLMOD_INCLUDE_DIR cholmod.h PATH_SUFFIXES suitesparse REQUIRED)
foreach(lib cholmod amd colamd camd ccolamd suitesparseconfig)
  find_library(SUITESPARSE_${lib} ${lib} REQUIRED)
  list(APPEND SUITESPARSE_LIBRARIES ${SUITESPARSE_${lib}})
endforeach()

execute_process(COMMAND git rev-parse --short HEAD WORKING_DIRECTORY ${CMAKE_SOURCE_DIR}
                OUTPUT_VARIABLE MMPS_GIT_REVISION OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
if(NOT MMPS_GIT_REVISION)
  set(MMPS_GIT_REVISION "unknown")
endif()
configure_file(lib/core/Version.hpp.in ${CMAKE_BINARY_DIR}/generated/core/Version.hpp @ONLY)

add_subdirectory(lib)
add_subdirectory(app)
add_subdirectory(utilities)

# The per-particle kernels compiled by nvcc: proves they are ready for the CUDA backend.
include(CheckLanguage)
check_language(CUDA)
if(CMAKE_CUDA_COMPILER)
  enable_language(CUDA)
  add_subdirectory(lib/backends/cuda)
else()
  message(STATUS "mmps: nvcc not found, the CUDA kernel check is skipped")
endif()

enable_testing()
add_subdirectory(tests)
if(MMPS_FUZZ)
  add_subdirectory(tests/fuzz)
endif()
