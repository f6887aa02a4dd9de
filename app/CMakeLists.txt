add_executable(fragaria main.cpp)
target_sources(fragaria PRIVATE cmd_scene.cpp)
target_include_directories(fragaria PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(fragaria PRIVATE CLI11::CLI11 fragaria_options)
target_link_libraries(fragaria PRIVATE fragaria_sim)
# The TUI: its model (no ncurses) is a library the tests link; the ncurses screen and the
# commands are in the executable.
add_subdirectory(tui)
target_sources(fragaria PRIVATE cmd_tui.cpp)
target_link_libraries(fragaria PRIVATE fragaria_tui)
