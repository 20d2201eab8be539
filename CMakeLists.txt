cmake_minimum_required(VERSION 3.25)
project(gtamp VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE RelWithDebInfo)
endif()

# Warnings for the project's own targets only (third-party headers are SYSTEM includes).
add_library(gtamp_warnings INTERFACE)
target_compile_options(gtamp_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor)
option(GTAMP_WERROR "Treat warnings of the project's own targets as errors" OFF)
if(GTAMP_WERROR)
  target_compile_options(gtamp_warnings INTERFACE -Werror)
endif()

# Sanitizers for every target of the project, e.g. -DGTAMP_SANITIZE=address,undefined
# (tools/run-sanitized-tests.sh) or thread. Third-party libraries stay uninstrumented.
set(GTAMP_SANITIZE "" CACHE STRING "Comma-separated -fsanitize= list for all targets (empty: none)")
if(GTAMP_SANITIZE)
  add_compile_options(-fsanitize=${GTAMP_SANITIZE} -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=${GTAMP_SANITIZE} -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
endif()

# libFuzzer targets (tests/fuzz): clang only; every target gets coverage instrumentation.
option(GTAMP_FUZZ "Build the libFuzzer targets in tests/fuzz (needs clang)" OFF)
if(GTAMP_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "GTAMP_FUZZ needs clang (CXX=clang++)")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(fcl REQUIRED)
find_package(ompl REQUIRED)
find_package(urdfdom REQUIRED)
find_package(assimp REQUIRED)
find_package(Qhull REQUIRED)
find_package(tinyxml2 REQUIRED)
find_package(Protobuf REQUIRED)
find_package(spdlog REQUIRED)
find_package(CLI11 REQUIRED)
find_package(SQLite3 REQUIRED)
find_package(Threads REQUIRED)

enable_testing()
find_package(GTest REQUIRED)
include(GoogleTest)

add_subdirectory(idl)
add_subdirectory(common)
add_subdirectory(services)
add_subdirectory(tools)
add_subdirectory(tests)

include(cmake/install.cmake)
