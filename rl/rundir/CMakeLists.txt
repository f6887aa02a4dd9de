# Every file of a run directory: its names, rows, readers and writers.
target_sources(fragaria_rl PRIVATE epochs.cpp events.cpp)
