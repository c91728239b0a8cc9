# Debian package of the CLI, the GUI and the bundled data (cpack -G DEB in the build folder).
# Distributable packages must be configured with -DMOTIONLAB_NATIVE=OFF.
set(CPACK_PACKAGE_NAME "motionlab")
set(CPACK_PACKAGE_VENDOR "MotionLab")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "Learn, inspect and author human motion with CRBMs and Gaussian-process latent variable models")
set(CPACK_PACKAGE_VERSION ${PROJECT_VERSION})
set(CPACK_PACKAGE_CONTACT "MotionLab developers")
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_GENERATOR "DEB;TGZ")
include(CPack)
