cmake_minimum_required(VERSION 3.16)
project(smcsynth VERSION 0.1.0 LANGUAGES CXX
        DESCRIPTION "Certified sliding-mode controller synthesis")

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(SMCSYNTH_BUILD_TESTS "Build the GoogleTest suites and register them with CTest" OFF)
option(SMCSYNTH_WERROR "Treat warnings in smcsynth's own code as errors" ON)
option(SMCSYNTH_RUNTIME_ONLY "Build only smcsynth::runtime (no Eigen, no solvers)" OFF)
option(SMCSYNTH_BUILD_BENCH "Build the Google Benchmark runtime benchmarks in bench/ (not run by CTest)" OFF)
option(SMCSYNTH_WITH_MPI "Build synth campaign with MPI: mpirun -n K shares the samples (OpenMPI, libopenmpi-dev)" OFF)
option(SMCSYNTH_BUILD_FUZZ "Build the libFuzzer targets in fuzz/ (clang; instruments smcsynth_synth, where the parsers live, for coverage)" OFF)
set(SMCSYNTH_SANITIZE "" CACHE STRING
    "Semicolon-separated sanitizers for our own targets, e.g. address;undefined")

list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)
include(SmcsynthWarnings)
include(GNUInstallDirs)

add_subdirectory(runtime)
if(NOT SMCSYNTH_RUNTIME_ONLY)
  add_subdirectory(models)
  add_subdirectory(verify)
  add_subdirectory(synth)
endif()

if(SMCSYNTH_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()

if(SMCSYNTH_BUILD_BENCH)
  add_subdirectory(bench)
endif()

if(SMCSYNTH_BUILD_FUZZ AND NOT SMCSYNTH_RUNTIME_ONLY)
  if(NOT SMCSYNTH_BUILD_TESTS)
    enable_testing()
  endif()
  add_subdirectory(fuzz)
endif()

include(SmcsynthPackage)
