# One build for the library, the CLI, the Python module and the tests.
# Configured with Debian's CMake 3.25 (/usr/bin/cmake) by scripts/build.sh.
cmake_minimum_required(VERSION 3.18)
project(constrained_uv VERSION 0.1.0 LANGUAGES CXX)

option(CUV_BUILD_TESTS "Build the C++ tests (ctest)" ON)
option(CUV_BUILD_BINDINGS "Build the pybind11 module cuv_native" ON)
# libFuzzer harnesses of tests/fuzz with ASan + UBSan on everything; needs
# clang (tests/fuzz/run.sh sets it up). Off by default.
option(CUV_BUILD_FUZZ "Build the libFuzzer harnesses (clang, ASan + UBSan)" OFF)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
# Release by default: NDEBUG, so no assert() can ever abort Blender.
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/native/cmake)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(OpenMesh REQUIRED)
find_package(SuiteSparse REQUIRED)
find_package(METIS REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(Threads REQUIRED)

if(CUV_BUILD_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "CUV_BUILD_FUZZ needs clang (CXX=clang++)")
  endif()
  # Every target: the sanitizers, and libFuzzer's coverage without its main.
  add_compile_options(-fsanitize=address,undefined,fuzzer-no-link -fno-sanitize-recover=undefined
                      -fno-omit-frame-pointer -g)
  add_link_options(-fsanitize=address,undefined)
endif()
add_subdirectory(native)
if(CUV_BUILD_BINDINGS)
  add_subdirectory(bindings)
endif()
if(CUV_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(CUV_BUILD_FUZZ)
  add_subdirectory(tests/fuzz)
endif()
