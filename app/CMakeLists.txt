add_executable(fragaria main.cpp cmd_report.cpp cmd_sweep.cpp)
target_include_directories(fragaria PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(fragaria PRIVATE CLI11::CLI11 fragaria_rl fragaria_options)
