planecast_add_app(planecast-report SOURCES main.cpp DEPS planecast::report planecast::net)
