if(TARGET fragaria_tui_model)
  fragaria_bench(bench_tui SOURCES bench_tui.cpp LIBS fragaria_tui_model)
endif()
