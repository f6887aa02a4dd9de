# fragaria_tui_model: the TUI's state and pure update functions, charts and the scene
# editor model, tested without a terminal. fragaria_tui: the ncurses screen and the
# training session (the real trainer once the picking world and the learners build).
add_library(fragaria_tui_model STATIC params_panel.cpp charts.cpp canvas.cpp layout.cpp scene_editor.cpp
            tui_model.cpp views.cpp dashboard_view.cpp dialog_view.cpp editor_view.cpp
            runs_view.cpp rescore_preview.cpp)
target_include_directories(fragaria_tui_model PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(fragaria_tui_model PUBLIC fragaria_sim fragaria_rl fragaria_options)

set(CURSES_NEED_WIDE TRUE)
find_package(Curses REQUIRED)
add_library(fragaria_tui STATIC screen.cpp watch_session.cpp)
target_include_directories(fragaria_tui PRIVATE ${CURSES_INCLUDE_DIRS})
target_link_libraries(fragaria_tui PUBLIC fragaria_tui_model PRIVATE ${CURSES_LIBRARIES} nlohmann_json::nlohmann_json)
# The trainer needs the picking environment (sim/picking_env.h) and the learners.
if(EXISTS ${PROJECT_SOURCE_DIR}/sim/picking_env.h AND EXISTS ${PROJECT_SOURCE_DIR}/rl/agents/config.h
   AND TARGET fragaria_rl)
  target_sources(fragaria_tui PRIVATE trainer_session.cpp)
  target_link_libraries(fragaria_tui PUBLIC fragaria_rl)
else()
  target_sources(fragaria_tui PRIVATE no_trainer_session.cpp)
endif()
