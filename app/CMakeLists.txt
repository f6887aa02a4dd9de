# The fragaria executable: one cmd_*.cpp per subcommand, registered in main.cpp.
file(GLOB command_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cmd_*.cpp)
# fragaria_cli: what main() checks of the command line before CLI11 parses it.
add_library(fragaria_cli STATIC suggest.cpp)
target_include_directories(fragaria_cli PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(fragaria_cli PUBLIC CLI11::CLI11 PRIVATE fragaria_options)
add_executable(fragaria main.cpp run_groups.cpp ${command_sources})
target_include_directories(fragaria PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(fragaria PRIVATE CLI11::CLI11 fragaria_cli fragaria_sim fragaria_rl
                                       fragaria_options)
if(TARGET fragaria_render)
  target_link_libraries(fragaria PRIVATE fragaria_render)
endif()
# The TUI: its model (no ncurses) is a library the tests link; the ncurses screen and the
# commands are in the executable.
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/tui/CMakeLists.txt)
  add_subdirectory(tui)
  target_link_libraries(fragaria PRIVATE fragaria_tui)
endif()
