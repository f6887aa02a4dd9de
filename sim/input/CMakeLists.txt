# fragaria_input: what every way in shares: the user-input error, number text, the settings
# declarations and their one validator, and the checked reading of input files. Below the
# rest of sim/ and rl/ so that a scene's task sections and a configuration are read by the
# same code; it knows nothing of either.
add_library(fragaria_input STATIC number_text.cpp settings.cpp text_file.cpp)
target_include_directories(fragaria_input PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(fragaria_input PUBLIC fragaria_options PRIVATE PkgConfig::TOMLPP)
