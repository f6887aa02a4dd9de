fragaria_test(rundir_epochs_test SOURCES epochs_test.cpp LIBS fragaria_rl TIMEOUT 60)
fragaria_test(rundir_events_test SOURCES events_test.cpp LIBS fragaria_rl TIMEOUT 60)
fragaria_test(rundir_actions_test SOURCES actions_test.cpp LIBS fragaria_rl TIMEOUT 60)
fragaria_test(rundir_records_test SOURCES records_test.cpp LIBS fragaria_rl TIMEOUT 60)
