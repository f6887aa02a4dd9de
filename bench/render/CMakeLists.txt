fragaria_bench(bench_render SOURCES bench_render.cpp LIBS fragaria_render)
# The same frame of the real picking world (scenes/four.toml), when the world is built.
if(TARGET fragaria_sim)
  fragaria_bench(bench_render_world SOURCES bench_render_world.cpp LIBS fragaria_render fragaria_sim)
endif()
