# planecast-phantom: write a synthetic DICOM CT study from a scene file (docs/phantom.md).
planecast_add_app(planecast-phantom SOURCES main.cpp
                  DEPS planecast::dicom_write planecast::phantom nlohmann_json::nlohmann_json)
