# Debian package of the CLI, the GUI and the bundled data (cpack -G DEB in the build folder),
# with the desktop integration: the .desktop file (opening .bvh, .asf, .amc and GP models),
# the icon, the MIME types shared-mime-info lacks, and AppStream metainfo.
# Distributable packages must be configured with -DMOTIONLAB_NATIVE=OFF.
if(MOTIONLAB_NATIVE)
  message(STATUS "MOTIONLAB_NATIVE=ON: a package built here runs only on CPUs like this one "
                 "(configure with -DMOTIONLAB_NATIVE=OFF for a distributable .deb)")
endif()
set(MOTIONLAB_PACKAGING_DIR ${CMAKE_CURRENT_LIST_DIR})
install(FILES ${MOTIONLAB_PACKAGING_DIR}/org.motionlab.MotionLab.desktop
        DESTINATION ${CMAKE_INSTALL_DATADIR}/applications)
install(FILES ${MOTIONLAB_PACKAGING_DIR}/org.motionlab.MotionLab.svg
        DESTINATION ${CMAKE_INSTALL_DATADIR}/icons/hicolor/scalable/apps)
install(FILES ${MOTIONLAB_PACKAGING_DIR}/org.motionlab.MotionLab.metainfo.xml
        DESTINATION ${CMAKE_INSTALL_DATADIR}/metainfo)
install(FILES ${MOTIONLAB_PACKAGING_DIR}/motionlab-mime.xml
        DESTINATION ${CMAKE_INSTALL_DATADIR}/mime/packages RENAME motionlab.xml)

if(MOTIONLAB_BUILD_TESTS)
  add_test(NAME packaging.validate COMMAND bash ${MOTIONLAB_PACKAGING_DIR}/validate.sh)
  set_tests_properties(packaging.validate PROPERTIES LABELS packaging SKIP_RETURN_CODE 77)
endif()

set(CPACK_PACKAGE_NAME "motionlab")
set(CPACK_PACKAGE_VENDOR "MotionLab")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "Learn, inspect and author human motion with CRBMs and Gaussian-process latent variable models")
set(CPACK_PACKAGE_DESCRIPTION "MotionLab learns models of human motion (GP-LVM, Bayesian GP-LVM, VGPDS, conditional RBMs) from motion capture (BVH, ASF/AMC, CSV), reconstructs missing joints, samples new motion and converts between the formats. Includes the CMU subject-35 benchmark data, the desktop application (motionlab) and the command line (motionlab-cli).")
set(CPACK_PACKAGE_VERSION ${PROJECT_VERSION})
set(CPACK_PACKAGE_CONTACT "MotionLab developers <motionlab@localhost>")
set(CPACK_PACKAGING_INSTALL_PREFIX "/usr")
set(CPACK_DEBIAN_PACKAGE_SECTION "science")
set(CPACK_DEBIAN_PACKAGE_PRIORITY "optional")
# Runtime libraries (Qt 6, VTK, OpenCV, ...) are found from the binaries by dpkg-shlibdeps;
# the data and desktop files need nothing more. The desktop, MIME and icon caches are
# refreshed by dpkg triggers of desktop-file-utils, shared-mime-info and the icon theme.
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
set(CPACK_DEBIAN_PACKAGE_RECOMMENDS "shared-mime-info, desktop-file-utils, hicolor-icon-theme")
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_GENERATOR "DEB;TGZ")
include(CPack)
