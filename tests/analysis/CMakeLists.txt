fragaria_test(analysis_statistics_test SOURCES statistics_test.cpp LIBS fragaria_rl TIMEOUT 120)
fragaria_test(analysis_run_log_test SOURCES run_log_test.cpp LIBS fragaria_rl TIMEOUT 60)
fragaria_test(analysis_report_test SOURCES report_test.cpp LIBS fragaria_rl TIMEOUT 60)
# Runs the fragaria binary: build it first.
fragaria_test(analysis_report_command_test SOURCES report_command_test.cpp LIBS fragaria_rl TIMEOUT 120)
if(TARGET fragaria)
  add_dependencies(analysis_report_command_test fragaria)
endif()
