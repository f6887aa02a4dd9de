fragaria_test(test_number_text SOURCES test_number_text.cpp LIBS fragaria_input)
fragaria_test(test_input_settings SOURCES test_settings.cpp LIBS fragaria_input)
fragaria_test(test_text_file SOURCES test_text_file.cpp LIBS fragaria_input PkgConfig::TOMLPP)

# The guard in front of toml++ against the undefined behaviour it prevents: toml++ compiled
# into the test (header-only) with the undefined-behaviour sanitiser aborting on it, and the
# settings reader compiled the same way (not fragaria_input, which uses Debian's library).
fragaria_test(test_toml_guard SOURCES test_toml_guard.cpp
              ${PROJECT_SOURCE_DIR}/sim/input/number_text.cpp
              ${PROJECT_SOURCE_DIR}/sim/input/settings.cpp
              ${PROJECT_SOURCE_DIR}/sim/input/text_file.cpp)
target_include_directories(test_toml_guard PRIVATE ${PROJECT_SOURCE_DIR})
target_compile_definitions(test_toml_guard PRIVATE TOML_HEADER_ONLY=1)
target_compile_options(test_toml_guard PRIVATE -fsanitize=undefined -fno-sanitize-recover=undefined)
target_link_options(test_toml_guard PRIVATE -fsanitize=undefined)
