find_package(GTest REQUIRED)
include(GoogleTest)

# fragaria_test(NAME SOURCES a.cpp b.cpp LIBS lib... [TIMEOUT seconds])
# One executable per unit under test; every TEST becomes its own ctest entry.
function(fragaria_test name)
  cmake_parse_arguments(ARG "" "TIMEOUT" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} GTest::gtest_main fragaria_options)
  target_compile_definitions(${name} PRIVATE
    FRAGARIA_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    FRAGARIA_TEST_DATA="${PROJECT_SOURCE_DIR}/tests/data"
    FRAGARIA_BINARY="$<$<TARGET_EXISTS:fragaria>:$<TARGET_FILE:fragaria>>")
  if(NOT ARG_TIMEOUT)
    set(ARG_TIMEOUT 300)
  endif()
  gtest_discover_tests(${name} WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
                       PROPERTIES TIMEOUT ${ARG_TIMEOUT} DISCOVERY_TIMEOUT 60)
endfunction()

# Each area keeps its tests in its own folder.
foreach(area sim rl rundir analysis experiment render app)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${area}/CMakeLists.txt)
    add_subdirectory(${area})
  endif()
endforeach()

# The readers under libFuzzer, when clang has it (tests/fuzz/).
if(TARGET fragaria_sim)
  include(fuzz.cmake)
endif()
