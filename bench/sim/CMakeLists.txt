# Benchmarks of the picking world.
if(TARGET fragaria_sim)
  fragaria_bench(env_bench SOURCES env_bench.cpp LIBS fragaria_sim)
endif()
