planecast_add_app(planecast-listen SOURCES main.cpp DEPS planecast::net)
