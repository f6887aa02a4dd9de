target_sources(fragaria_rl PRIVATE
  binary_io.cpp
  checkpoints.cpp
  metrics.cpp
  progress.cpp
  run_files.cpp
  run_records.cpp
  sweep.cpp
  sweep_runner.cpp)
target_link_libraries(fragaria_rl PRIVATE PkgConfig::TOMLPP)
# The trainer runs the picking world: rl/experiment is the one part of rl that uses sim.
if(TARGET fragaria_sim)
  target_sources(fragaria_rl PRIVATE evaluation.cpp experiment_config.cpp live_params.cpp replay.cpp
                                     rescore.cpp trainer.cpp trainer_state.cpp)
  target_link_libraries(fragaria_rl PUBLIC fragaria_sim)
  # The sweep planner checks each run's configuration with the trainer's settings.
  target_compile_definitions(fragaria_rl PUBLIC FRAGARIA_HAS_TRAINER)
endif()
