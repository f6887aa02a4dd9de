# Tests of fragaria_sim. The scene stage (scene files, randomisation, geometry, mesh files,
# reward) and the world stage (robot, World, PickingEnv) each add their own.

# fragaria_input (sim/input/) is built without the world too.
add_subdirectory(input)

if(NOT TARGET fragaria_sim)
  return()
endif()

fragaria_test(test_geometry SOURCES test_geometry.cpp LIBS fragaria_sim)
fragaria_test(test_reward SOURCES test_reward.cpp LIBS fragaria_sim)
fragaria_test(test_scene_file SOURCES test_scene_file.cpp LIBS fragaria_sim)
fragaria_test(test_scene_random SOURCES test_scene_random.cpp LIBS fragaria_sim)
fragaria_test(test_mesh_file SOURCES test_mesh_file.cpp LIBS fragaria_sim)

# World stage.
fragaria_test(test_robot_model SOURCES test_robot_model.cpp LIBS fragaria_sim)
fragaria_test(test_world SOURCES test_world.cpp LIBS fragaria_sim)
fragaria_test(test_picking_env SOURCES test_picking_env.cpp LIBS fragaria_sim)
fragaria_test(test_scripted_policy SOURCES test_scripted_policy.cpp LIBS fragaria_sim TIMEOUT 120)

# The authors' world: the preset's config (read through the settings, as `train --config`
# reads it) and scenes against shared/facts/authors-world.md.
if(TARGET fragaria_rl)
  fragaria_test(test_authors_world SOURCES test_authors_world.cpp LIBS fragaria_sim fragaria_rl)
endif()
