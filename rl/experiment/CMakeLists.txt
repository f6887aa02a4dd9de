target_sources(fragaria_rl PRIVATE
  binary_io.cpp
  live_params.cpp
  metrics.cpp
  progress.cpp
  run_files.cpp
  settings.cpp)
target_link_libraries(fragaria_rl PRIVATE PkgConfig::TOMLPP)
# The trainer runs the picking world: rl/experiment is the one part of rl that uses sim.
if(TARGET fragaria_sim)
  target_sources(fragaria_rl PRIVATE experiment_config.cpp trainer.cpp)
  target_link_libraries(fragaria_rl PUBLIC fragaria_sim)
endif()
