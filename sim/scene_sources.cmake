# The scene stage of fragaria_sim: scene files, randomisation, geometry, mesh files, reward.
target_sources(fragaria_sim PRIVATE
  ${CMAKE_CURRENT_LIST_DIR}/geometry.cpp
  ${CMAKE_CURRENT_LIST_DIR}/mesh_file.cpp
  ${CMAKE_CURRENT_LIST_DIR}/reward.cpp
  ${CMAKE_CURRENT_LIST_DIR}/scene_file.cpp
  ${CMAKE_CURRENT_LIST_DIR}/scene_geometry_check.cpp
  ${CMAKE_CURRENT_LIST_DIR}/scene_random.cpp
  ${CMAKE_CURRENT_LIST_DIR}/scene_text.cpp
)
