target_sources(fragaria_rl PRIVATE gemm.cpp layers.cpp optim.cpp serialize.cpp team_choice.cpp workers.cpp)

# The update's threads are rl/nn/workers.h's (std::thread); Eigen runs single-threaded.
find_package(Threads REQUIRED)
target_link_libraries(fragaria_rl PUBLIC Threads::Threads)
# GCC 12 reports false maybe-uninitialized warnings inside its own AVX-512 intrinsics when
# Eigen's packet code is inlined (not in our code).
set_property(SOURCE gemm.cpp layers.cpp optim.cpp serialize.cpp team_choice.cpp workers.cpp TARGET_DIRECTORY fragaria_rl APPEND PROPERTY COMPILE_OPTIONS
             -Wno-maybe-uninitialized)
# GCC 12's _mm512_max_ps passes _mm512_undefined_ps() as its unused source operand, which
# -Wuninitialized reports.
set_property(SOURCE gemm.cpp TARGET_DIRECTORY fragaria_rl APPEND PROPERTY COMPILE_OPTIONS
             -Wno-uninitialized)
# Eigen's matrix products put their packed blocks (up to 256 KiB at our sizes) on the stack
# below this limit and on the heap above it; 1 MiB keeps every single-threaded update free of
# allocations (tests/rl/no_allocation_test.cpp).
target_compile_definitions(fragaria_rl PUBLIC EIGEN_STACK_ALLOCATION_LIMIT=1048576)

# Optional: let Eigen's products call OpenBLAS's sgemm (measured in docs/performance.md,
# "Learners"; needs libopenblas-dev). Off by default: with this machine's
# OPENBLAS_CORETYPE=Haswell, OpenBLAS is slower than Eigen on one thread.
option(FRAGARIA_EIGEN_BLAS "Eigen products through OpenBLAS (EIGEN_USE_BLAS)" OFF)
if(FRAGARIA_EIGEN_BLAS)
  set(BLA_VENDOR OpenBLAS)
  find_package(BLAS REQUIRED)
  target_compile_definitions(fragaria_rl PUBLIC EIGEN_USE_BLAS)
  target_link_libraries(fragaria_rl PUBLIC BLAS::BLAS)
endif()
