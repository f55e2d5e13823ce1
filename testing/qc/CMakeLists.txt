# Calcium scoring (libs/qc) validated on the anatomical chest phantom's calcified plaques (issue
# 30): the phantom written as a DICOM study, read back, scored on the acquired slices.
planecast_add_test(planecast_qc_phantom_tests LABEL fast SOURCES calcium_phantom_test.cpp
                   DEPS planecast::qc planecast::dicom planecast::dicom_write planecast::phantom
                        planecast::imageio planecast::core)
