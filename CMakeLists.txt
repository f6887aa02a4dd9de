cmake_minimum_required(VERSION 3.25)
project(fragaria VERSION 0.1.0 LANGUAGES CXX)

# A workbench for robotic strawberry picking with reinforcement learning:
# sim/ (Bullet picking world; sim/input/: settings schema, input errors and files), rl/ (learners, experiments, statistics),
# render/ (OSMesa frames and figures), app/ (the fragaria command and TUI).

option(FRAGARIA_NATIVE "Optimise for this machine's vector units (-march=native)" ON)
option(FRAGARIA_SANITIZE "Build with the address and undefined-behaviour sanitisers" OFF)
option(FRAGARIA_TESTS "Build the GoogleTest suite" ON)
option(FRAGARIA_BENCH "Build the Google Benchmark programs" ON)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
set(CMAKE_CXX_FLAGS_RELEASE "-O3 -DNDEBUG")

# Every target of ours links this: language level, warnings, vector units, sanitisers.
add_library(fragaria_options INTERFACE)
target_compile_features(fragaria_options INTERFACE cxx_std_20)
target_compile_options(fragaria_options INTERFACE -Wall -Wextra)
# GCC 12 reports false 'may be used uninitialized' warnings inside its own AVX-512
# intrinsics headers whenever Eigen is inlined with -march=native.
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  target_compile_options(fragaria_options INTERFACE -Wno-maybe-uninitialized)
endif()
if(FRAGARIA_NATIVE)
  target_compile_options(fragaria_options INTERFACE -march=native)
endif()
if(FRAGARIA_SANITIZE)
  target_compile_options(fragaria_options INTERFACE -fsanitize=address,undefined -fno-omit-frame-pointer)
  target_link_options(fragaria_options INTERFACE -fsanitize=address,undefined)
endif()

find_package(Threads REQUIRED)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(PkgConfig REQUIRED)
pkg_check_modules(TOMLPP REQUIRED IMPORTED_TARGET tomlplusplus)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)

# One folder, one library. Each folder's CMakeLists.txt finds its own heavy dependencies.
foreach(folder sim rl render app)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${folder}/CMakeLists.txt)
    add_subdirectory(${folder})
  endif()
endforeach()

if(FRAGARIA_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(FRAGARIA_BENCH)
  add_subdirectory(bench)
endif()
