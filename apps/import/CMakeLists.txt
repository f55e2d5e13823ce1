# planecast-import: one DICOM series → oriented stack (NRRD/NIfTI/MHA) + JSON sidecar.
planecast_add_app(planecast-import SOURCES main.cpp DEPS planecast::dicom planecast::volume)
