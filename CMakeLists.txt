cmake_minimum_required(VERSION 3.20)
project(lightopt VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(LIGHTOPT_BUILD_TESTS "Build the native tests" ON)
option(LIGHTOPT_BUILD_BENCHMARKS "Build the benchmarks" ON)
set(LIGHTOPT_SANITIZE "" CACHE STRING "Sanitizers for every target, e.g. address,undefined")
option(LIGHTOPT_FUZZ "Build the libFuzzer targets of tests/fuzz (clang only)" OFF)

if(LIGHTOPT_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "LIGHTOPT_FUZZ needs clang (libFuzzer): configure with -DCMAKE_CXX_COMPILER=clang++")
  endif()
  # A fuzzer without sanitizers finds only crashes; coverage instrumentation
  # everywhere, libFuzzer's main only in the fuzz targets.
  if(NOT LIGHTOPT_SANITIZE)
    set(LIGHTOPT_SANITIZE address,undefined)
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()

if(LIGHTOPT_SANITIZE)
  add_compile_options(-fsanitize=${LIGHTOPT_SANITIZE} -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=${LIGHTOPT_SANITIZE})
endif()

add_subdirectory(native)

if(LIGHTOPT_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
  if(LIGHTOPT_BUILD_BENCHMARKS)
    add_subdirectory(bench)  # uses the tests' procedural scenes
  endif()
endif()
if(LIGHTOPT_FUZZ)
  add_subdirectory(tests/fuzz)
endif()
