target_sources(fragaria_rl PRIVATE csv_table.cpp)
