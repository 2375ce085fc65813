# Aligning two motions in time: DTW in a band, the warp curve, recovery of known warps.
kinema_add_tests(kinema_align_tests
  SOURCES align_test.cpp
  LIBRARIES kinema_align)
