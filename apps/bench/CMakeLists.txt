# planecast-bench: the sweep of samplers × steps × classification × threads (docs/bench.md).
planecast_add_app(planecast-bench SOURCES main.cpp DEPS planecast::bench planecast::render)
