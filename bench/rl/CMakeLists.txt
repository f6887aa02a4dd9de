fragaria_bench(rl_updates_bench SOURCES updates_bench.cpp LIBS fragaria_rl)
fragaria_bench(pendulum_learning SOURCES pendulum_learning.cpp LIBS fragaria_rl)
