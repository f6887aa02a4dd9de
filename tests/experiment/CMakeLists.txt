fragaria_test(test_settings SOURCES test_settings.cpp LIBS fragaria_rl)
fragaria_test(test_run_files SOURCES test_run_files.cpp LIBS fragaria_rl)
fragaria_test(test_metrics SOURCES test_metrics.cpp LIBS fragaria_rl)
fragaria_test(test_live_params SOURCES test_live_params.cpp LIBS fragaria_rl)
fragaria_test(test_progress SOURCES test_progress.cpp LIBS fragaria_rl)

# Sweeps. fake_train stands in for `fragaria train` (same run-directory contract)
# so that the runner, a killed sweep and a real Slurm can be tested in seconds.
add_executable(fake_train fake_train.cpp)
target_link_libraries(fake_train PRIVATE PkgConfig::TOMLPP fragaria_options)
fragaria_test(test_sweep SOURCES test_sweep.cpp LIBS fragaria_rl)
