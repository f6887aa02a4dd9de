find_package(benchmark REQUIRED)

# fragaria_bench(NAME SOURCES a.cpp LIBS lib...): a Google Benchmark program.
function(fragaria_bench name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} benchmark::benchmark fragaria_options)
  target_compile_definitions(${name} PRIVATE FRAGARIA_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endfunction()

foreach(area sim rl experiment render app)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${area}/CMakeLists.txt)
    add_subdirectory(${area})
  endif()
endforeach()
