target_sources(fragaria_rl PRIVATE
  binary_io.cpp
  live_params.cpp
  metrics.cpp
  progress.cpp
  run_files.cpp
  settings.cpp)
target_link_libraries(fragaria_rl PRIVATE PkgConfig::TOMLPP)
