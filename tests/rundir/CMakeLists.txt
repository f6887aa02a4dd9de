fragaria_test(rundir_epochs_test SOURCES epochs_test.cpp LIBS fragaria_rl TIMEOUT 60)
fragaria_test(rundir_events_test SOURCES events_test.cpp LIBS fragaria_rl TIMEOUT 60)
