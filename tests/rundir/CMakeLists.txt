fragaria_test(rundir_epochs_test SOURCES epochs_test.cpp LIBS fragaria_rl TIMEOUT 60)
