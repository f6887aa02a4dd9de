# Tests of fragaria_sim. The scene stage (scene files, randomisation, geometry, mesh files,
# reward) and the world stage (robot, World, PickingEnv) each add their own.
if(NOT TARGET fragaria_sim)
  return()
endif()

fragaria_test(test_geometry SOURCES test_geometry.cpp LIBS fragaria_sim)
fragaria_test(test_reward SOURCES test_reward.cpp LIBS fragaria_sim)
