# The command line's typo suggestions; the TUI: its model, charts, views and scene editor
# without a terminal, and end-to-end runs of the real executable inside tmux.
fragaria_test(test_suggest SOURCES test_suggest.cpp LIBS fragaria_cli)
if(NOT TARGET fragaria_tui_model)
  return()
endif()
fragaria_test(test_tui_params_panel SOURCES test_params_panel.cpp LIBS fragaria_tui_model fragaria_rl)
fragaria_test(test_tui_charts SOURCES test_charts.cpp LIBS fragaria_tui_model)
fragaria_test(test_tui_scene_editor SOURCES test_scene_editor.cpp LIBS fragaria_tui_model)
fragaria_test(test_tui_model SOURCES test_tui_model.cpp LIBS fragaria_tui_model fragaria_rl)
fragaria_test(test_tui_views SOURCES test_tui_views.cpp LIBS fragaria_tui_model)
fragaria_test(test_tui_rescore_preview SOURCES test_rescore_preview.cpp LIBS fragaria_tui_model fragaria_rl)
fragaria_test(test_tui_e2e SOURCES test_tui_e2e.cpp LIBS fragaria_tui_model TIMEOUT 240)
fragaria_test(test_input_files SOURCES test_input_files.cpp TIMEOUT 240)
