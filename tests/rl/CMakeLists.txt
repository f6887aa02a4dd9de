fragaria_test(rl_nn_layers_test SOURCES nn_layers_test.cpp LIBS fragaria_rl)
fragaria_test(rl_losses_test SOURCES losses_test.cpp LIBS fragaria_rl)
fragaria_test(rl_learning_test SOURCES learning_test.cpp LIBS fragaria_rl TIMEOUT 200)
