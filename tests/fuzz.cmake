# The libFuzzer target (tests/fuzz/): built with clang, as a project of its own beside the
# g++ build, when clang with libFuzzer is present; then a short run over the corpus is a
# test (FuzzInputs.Corpus) that fails on a crash, a sanitiser's finding or an exception
# other than InputError. Without clang the suite says so once, at configure time, and goes on.
option(FRAGARIA_FUZZ "Build the libFuzzer target of the input readers when clang has libFuzzer" ON)
if(NOT FRAGARIA_FUZZ)
  return()
endif()

find_program(FRAGARIA_FUZZ_CXX NAMES clang++ clang++-14 clang++-15 clang++-16
             DOC "clang++ for the libFuzzer target")
set(fuzz_usable OFF)
if(FRAGARIA_FUZZ_CXX)
  # libFuzzer is in a package of its own (libclang-rt-dev): try linking a target with it.
  set(probe_dir ${CMAKE_CURRENT_BINARY_DIR}/fuzz-probe)
  file(WRITE ${probe_dir}/probe.cpp
       "#include <cstddef>\n#include <cstdint>\n"
       "extern \"C\" int LLVMFuzzerTestOneInput(const std::uint8_t*, std::size_t) { return 0; }\n")
  execute_process(COMMAND ${FRAGARIA_FUZZ_CXX} -fsanitize=fuzzer,address,undefined
                          probe.cpp -o probe
                  WORKING_DIRECTORY ${probe_dir} RESULT_VARIABLE probe_failed
                  OUTPUT_QUIET ERROR_QUIET)
  if(NOT probe_failed)
    set(fuzz_usable ON)
  endif()
endif()
if(NOT fuzz_usable)
  message(STATUS "fuzz: no clang++ with libFuzzer (Debian: clang libclang-rt-dev); "
                 "tests/fuzz is not built and FuzzInputs.Corpus does not run")
  return()
endif()

include(ExternalProject)
set(fuzz_dir ${CMAKE_CURRENT_BINARY_DIR}/fuzz)
set(fuzz_args -G ${CMAKE_GENERATOR} -DCMAKE_CXX_COMPILER=${FRAGARIA_FUZZ_CXX}
              -DFRAGARIA_SOURCE_DIR=${PROJECT_SOURCE_DIR})
if(CMAKE_CXX_COMPILER_LAUNCHER)
  list(APPEND fuzz_args -DCMAKE_CXX_COMPILER_LAUNCHER=${CMAKE_CXX_COMPILER_LAUNCHER})
endif()
# BUILD_ALWAYS: the sub-build is incremental, and sees the changes to the sources it shares.
ExternalProject_Add(fragaria_fuzz
  SOURCE_DIR ${CMAKE_CURRENT_SOURCE_DIR}/fuzz
  BINARY_DIR ${fuzz_dir}
  CMAKE_ARGS ${fuzz_args}
  BUILD_ALWAYS ON
  BUILD_COMMAND ${CMAKE_COMMAND} --build . -j 2
  INSTALL_COMMAND "")

# 2,000 inputs past the corpus (new finds go to a scratch folder, emptied each time, never
# into the corpus); a finding is left in the build folder as fuzz/crash-* (or leak-*,
# timeout-*), for `build/tests/fuzz/fuzz_inputs FILE` to replay.
add_test(NAME FuzzInputs.Corpus
  COMMAND sh -c "rm -rf new-inputs && mkdir new-inputs && exec ./fuzz_inputs -runs=2000 \
-max_total_time=120 -timeout=20 -rss_limit_mb=4096 -artifact_prefix=${fuzz_dir}/ \
new-inputs ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/corpus"
  WORKING_DIRECTORY ${fuzz_dir})
set_tests_properties(FuzzInputs.Corpus PROPERTIES TIMEOUT 300)
