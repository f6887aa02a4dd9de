# Tests of the picking world (fragaria_sim).
fragaria_test(test_robot_model SOURCES test_robot_model.cpp LIBS fragaria_sim)
