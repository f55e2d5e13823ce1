planecast_add_app(planecast-fetch SOURCES main.cpp DEPS planecast::net)
