fragaria_test(rl_gemm_test SOURCES gemm_test.cpp LIBS fragaria_rl)
fragaria_test(rl_workers_test SOURCES workers_test.cpp LIBS fragaria_rl)
fragaria_test(rl_team_choice_test SOURCES team_choice_test.cpp LIBS fragaria_rl)
fragaria_test(rl_nn_layers_test SOURCES nn_layers_test.cpp LIBS fragaria_rl)
fragaria_test(rl_losses_test SOURCES losses_test.cpp LIBS fragaria_rl)
fragaria_test(rl_learning_test SOURCES learning_test.cpp LIBS fragaria_rl TIMEOUT 200)
fragaria_test(rl_agent_test SOURCES agent_test.cpp LIBS fragaria_rl)
fragaria_test(rl_optim_test SOURCES optim_test.cpp LIBS fragaria_rl)
fragaria_test(rl_no_allocation_test SOURCES no_allocation_test.cpp LIBS fragaria_rl)

# GCC 12's false maybe-uninitialized warnings inside its AVX-512 intrinsics (Eigen's packet
# code inlined into the tests; see rl/nn/CMakeLists.txt).
foreach(t rl_gemm_test rl_nn_layers_test rl_losses_test rl_learning_test rl_agent_test rl_optim_test
          rl_no_allocation_test)
  target_compile_options(${t} PRIVATE -Wno-maybe-uninitialized)
endforeach()
