# Statistics and the report tables. Boost.Math is header-only (libboost-math-dev).
find_package(Boost REQUIRED)
target_sources(fragaria_rl PRIVATE csv_table.cpp run_log.cpp statistics.cpp table_text.cpp report.cpp
  report_format.cpp)
target_link_libraries(fragaria_rl PUBLIC Boost::headers)
