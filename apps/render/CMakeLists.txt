# planecast-render: a scene file → a volume-rendered image (PNG sRGB 8-bit or EXR linear float).
planecast_add_app(planecast-render SOURCES main.cpp
  DEPS planecast::scene planecast::render planecast::volume planecast::imageio
       planecast::qc)
