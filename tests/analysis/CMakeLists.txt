fragaria_test(analysis_statistics_test SOURCES statistics_test.cpp LIBS fragaria_rl TIMEOUT 120)
