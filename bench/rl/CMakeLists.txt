fragaria_bench(rl_updates_bench SOURCES updates_bench.cpp LIBS fragaria_rl)
fragaria_bench(pendulum_learning SOURCES pendulum_learning.cpp LIBS fragaria_rl)
# See rl/nn/CMakeLists.txt: false warnings from GCC 12's AVX-512 intrinsics.
target_compile_options(rl_updates_bench PRIVATE -Wno-maybe-uninitialized)
target_compile_options(pendulum_learning PRIVATE -Wno-maybe-uninitialized)
