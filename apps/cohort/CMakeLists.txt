planecast_add_app(planecast-cohort SOURCES main.cpp DEPS planecast::cohort)
