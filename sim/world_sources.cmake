# The world engineer's part of fragaria_sim: robot model, Bullet world, the
# picking environment and the scripted policy.
target_sources(fragaria_sim PRIVATE
  ${CMAKE_CURRENT_LIST_DIR}/robot_model.cpp
  ${CMAKE_CURRENT_LIST_DIR}/world.cpp
  ${CMAKE_CURRENT_LIST_DIR}/inverse_kinematics.cpp
  ${CMAKE_CURRENT_LIST_DIR}/picking_env.cpp
  ${CMAKE_CURRENT_LIST_DIR}/scripted_policy.cpp)
