# fragaria_sim: the picking world (scene spec and files, meshes, robot, Bullet
# world, contacts, reward, the environment). Bullet, urdfdom, assimp and
# tomlplusplus are included only in this folder's .cpp files.

# fragaria_input (sim/input/): the settings' declarations and validator, input errors and
# files. rl/ uses it too, so it is built whether or not the world is.
add_subdirectory(input)
if(NOT EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/scene_sources.cmake AND
   NOT EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/world_sources.cmake)
  return()  # nothing to build yet
endif()

find_package(Bullet REQUIRED)
find_package(urdfdom REQUIRED)
find_package(assimp REQUIRED)

add_library(fragaria_sim STATIC)
target_include_directories(fragaria_sim PUBLIC ${PROJECT_SOURCE_DIR})
target_include_directories(fragaria_sim SYSTEM PRIVATE ${BULLET_INCLUDE_DIR} ${urdfdom_INCLUDE_DIRS})
target_link_libraries(fragaria_sim
  PUBLIC Eigen3::Eigen fragaria_input fragaria_options
  PRIVATE ${BULLET_LIBRARIES} ${urdfdom_LIBRARIES} assimp::assimp PkgConfig::TOMLPP)

# Sources, grouped by stage of the pipeline.
include(${CMAKE_CURRENT_SOURCE_DIR}/scene_sources.cmake OPTIONAL)
include(${CMAKE_CURRENT_SOURCE_DIR}/world_sources.cmake OPTIONAL)
