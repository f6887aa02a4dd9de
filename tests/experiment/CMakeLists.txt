fragaria_test(test_settings SOURCES test_settings.cpp LIBS fragaria_rl)
fragaria_test(test_run_files SOURCES test_run_files.cpp LIBS fragaria_rl)
fragaria_test(test_metrics SOURCES test_metrics.cpp LIBS fragaria_rl)
fragaria_test(test_live_params SOURCES test_live_params.cpp LIBS fragaria_rl)
