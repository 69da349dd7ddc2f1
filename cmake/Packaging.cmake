# `cpack -G DEB` in the build directory: a Debian package of the installed files (bin/rpr,
# share/rpr, share/doc/rpr). Its dependencies are computed by dpkg-shlibdeps from the libraries
# rpr links (libtorch, OpenCV, yaml-cpp, ...), all of them Debian 12 packages. A binary built with
# RPR_NATIVE=ON runs only on CPUs with this machine's instruction set: configure a package meant
# for other machines with -DRPR_NATIVE=OFF.
set(CPACK_GENERATOR DEB)
set(CPACK_PACKAGE_NAME rpr)
set(CPACK_PACKAGE_VERSION ${PROJECT_VERSION})
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "${PROJECT_DESCRIPTION}")
set(CPACK_PACKAGE_CONTACT "rpr maintainers <rpr-maintainers@users.noreply.github.com>")
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_RESOURCE_FILE_LICENSE ${PROJECT_SOURCE_DIR}/LICENSE)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_SECTION science)
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
# gnuplot draws the report figures (rpr runs it as a program, so shlibdeps cannot see it).
set(CPACK_DEBIAN_PACKAGE_RECOMMENDS "gnuplot-nox")
include(CPack)
