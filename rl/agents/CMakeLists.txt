set(fragaria_agent_sources agent.cpp config.cpp ddpg.cpp losses.cpp networks.cpp replay_buffer.cpp sac.cpp
    soft_agent.cpp tqc.cpp)
target_sources(fragaria_rl PRIVATE ${fragaria_agent_sources})
# See rl/nn/CMakeLists.txt: false warnings from GCC 12's AVX-512 intrinsics.
set_property(SOURCE ${fragaria_agent_sources} TARGET_DIRECTORY fragaria_rl APPEND PROPERTY COMPILE_OPTIONS
             -Wno-maybe-uninitialized)
