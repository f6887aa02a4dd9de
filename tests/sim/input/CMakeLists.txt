fragaria_test(test_number_text SOURCES test_number_text.cpp LIBS fragaria_input)
fragaria_test(test_input_settings SOURCES test_settings.cpp LIBS fragaria_input)
fragaria_test(test_text_file SOURCES test_text_file.cpp LIBS fragaria_input PkgConfig::TOMLPP)
