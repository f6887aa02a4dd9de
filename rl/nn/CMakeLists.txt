target_sources(fragaria_rl PRIVATE layers.cpp optim.cpp serialize.cpp)

# Eigen's parallel products need OpenMP (Eigen::setNbThreads is a no-op without it).
find_package(OpenMP REQUIRED COMPONENTS CXX)
target_link_libraries(fragaria_rl PUBLIC OpenMP::OpenMP_CXX)
# GCC 12 reports false maybe-uninitialized warnings inside its own AVX-512 intrinsics when
# Eigen's packet code is inlined (not in our code).
set_property(SOURCE layers.cpp optim.cpp serialize.cpp TARGET_DIRECTORY fragaria_rl APPEND PROPERTY COMPILE_OPTIONS
             -Wno-maybe-uninitialized)
