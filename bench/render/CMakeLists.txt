fragaria_bench(bench_render SOURCES bench_render.cpp LIBS fragaria_render)
