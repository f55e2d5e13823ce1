# planecast-scan: list the series (and skipped files) in a DICOM folder.
planecast_add_app(planecast-scan SOURCES main.cpp DEPS planecast::dicom)
