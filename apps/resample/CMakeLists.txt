# planecast-resample: an oriented stack (NRRD/NIfTI/MHA) → a regular orthogonal grid + JSON sidecar.
planecast_add_app(planecast-resample SOURCES main.cpp DEPS planecast::volume)
