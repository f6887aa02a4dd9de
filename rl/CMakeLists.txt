# fragaria_rl: learning. nn/ (layers, GFWN, Adam), agents/ (TQC, SAC, DDPG, replay
# buffer), rundir/ (the files of a run directory), experiment/ (trainer, metrics),
# analysis/ (statistics, report tables). Each part adds its sources with target_sources().
add_library(fragaria_rl STATIC)
target_include_directories(fragaria_rl PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(fragaria_rl PUBLIC Eigen3::Eigen fragaria_input fragaria_options)
foreach(part nn agents rundir analysis experiment)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${part}/CMakeLists.txt)
    add_subdirectory(${part})
  endif()
endforeach()
