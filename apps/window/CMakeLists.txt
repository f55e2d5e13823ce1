# planecast-window: a windowed 2-D plane (or montage) of a volume file or a DICOM series folder.
planecast_add_app(planecast-window SOURCES main.cpp
  DEPS planecast::window planecast::imageio planecast::volume)
