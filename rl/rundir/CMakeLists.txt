# Every file of a run directory: its names, rows, readers and writers, and its lock.
target_sources(fragaria_rl PRIVATE actions.cpp contacts.cpp episode_terms.cpp episodes.cpp epochs.cpp
                                   events.cpp layout.cpp learner.cpp number_csv.cpp
                                   run_lock.cpp)
target_link_libraries(fragaria_rl PRIVATE nlohmann_json::nlohmann_json)
