# The libFuzzer target for the scene, config and schedule readers (fuzz_inputs.cpp), built
# with clang: -fsanitize=fuzzer,address,undefined. A project of its own, since the main build
# uses g++; the main build drives it when clang with libFuzzer is present (tests/fuzz.cmake).
# It compiles only the readers' sources (and what they call), and toml++ header-only, so that
# the sanitisers see inside the parser too.
cmake_minimum_required(VERSION 3.25)
project(fragaria_fuzz LANGUAGES CXX)

set(FRAGARIA_SOURCE_DIR "${CMAKE_CURRENT_SOURCE_DIR}/../.." CACHE PATH "fragaria's source tree")
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(Bullet REQUIRED)  # the scene check's convex hulls (LinearMath)
find_package(urdfdom REQUIRED)
find_package(assimp REQUIRED)

set(src ${FRAGARIA_SOURCE_DIR})
add_executable(fuzz_inputs fuzz_inputs.cpp
  # fragaria_input: numbers, settings, input files
  ${src}/sim/input/number_text.cpp ${src}/sim/input/settings.cpp ${src}/sim/input/text_file.cpp
  # the scene stage of fragaria_sim, and the robot model the scene check reads
  ${src}/sim/geometry.cpp ${src}/sim/mesh_file.cpp ${src}/sim/reward.cpp
  ${src}/sim/scene_file.cpp ${src}/sim/scene_geometry_check.cpp ${src}/sim/scene_random.cpp
  ${src}/sim/scene_text.cpp ${src}/sim/robot_model.cpp
  # the run's configuration and the schedule
  ${src}/rl/agents/config.cpp ${src}/rl/experiment/experiment_config.cpp
  ${src}/rl/experiment/live_params.cpp)
target_include_directories(fuzz_inputs PRIVATE ${src})
target_include_directories(fuzz_inputs SYSTEM PRIVATE ${BULLET_INCLUDE_DIR} ${urdfdom_INCLUDE_DIRS})
target_compile_definitions(fuzz_inputs PRIVATE TOML_HEADER_ONLY=1
                           FRAGARIA_SOURCE_DIR="${src}")
target_compile_options(fuzz_inputs PRIVATE -include ${CMAKE_CURRENT_SOURCE_DIR}/toml_as_debian.h)
set(sanitizers -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=undefined)
target_compile_options(fuzz_inputs PRIVATE -O1 -g -fno-omit-frame-pointer ${sanitizers})
target_link_options(fuzz_inputs PRIVATE ${sanitizers})
target_link_libraries(fuzz_inputs PRIVATE Eigen3::Eigen ${BULLET_LIBRARIES} ${urdfdom_LIBRARIES}
                      assimp::assimp)
