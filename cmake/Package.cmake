# The Debian package (`make deb`): CPack's DEB generator. Dependencies come from the shared
# libraries the programs and the plugin link (dpkg-shlibdeps), plus the data espeak-ng reads.
# packaging/ holds the maintainer scripts (the system user, the service enabled), the conffiles
# and the files of /usr/share/doc/blindnav.
set(CPACK_GENERATOR DEB)
set(CPACK_PACKAGE_NAME blindnav)
set(CPACK_PACKAGE_VENDOR "the blindnav developers")
set(BLINDNAV_MAINTAINER "blindnav developers <blindnav@example.org>" CACHE STRING "the package's Maintainer")
set(CPACK_PACKAGE_CONTACT "${BLINDNAV_MAINTAINER}")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "navigation aid for blind and visually impaired people")
set(CPACK_PACKAGE_DESCRIPTION
    "The daemon of a wearable navigation aid: a camera on glasses, buttons,
vibration motors and an earpiece. A sighted helper records a route once
(a visual SLAM map); the blind user checks it and walks it, guided by
speech, earcons and vibration, and warned of obstacles.")
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_SECTION misc)
set(CPACK_DEBIAN_PACKAGE_PRIORITY optional)
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
# systemd: the unit (Type=notify, a watchdog) and systemd-sysusers, which makes the user.
set(CPACK_DEBIAN_PACKAGE_DEPENDS "espeak-ng-data, systemd")
set(CPACK_DEBIAN_PACKAGE_CONTROL_EXTRA
    "${CMAKE_SOURCE_DIR}/packaging/postinst;${CMAKE_SOURCE_DIR}/packaging/prerm;${CMAKE_SOURCE_DIR}/packaging/postrm;${CMAKE_SOURCE_DIR}/packaging/conffiles")
set(CPACK_DEBIAN_PACKAGE_CONTROL_STRICT_PERMISSION ON)
set(CPACK_STRIP_FILES ON)
install(FILES packaging/README.Debian packaging/copyright DESTINATION ${CMAKE_INSTALL_DOCDIR})
# Debian wants the changelog compressed, reproducibly (no name or time in the gzip header).
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/packaging/changelog)
execute_process(COMMAND gzip -9nc ${CMAKE_SOURCE_DIR}/packaging/changelog
                OUTPUT_FILE ${CMAKE_BINARY_DIR}/changelog.gz COMMAND_ERROR_IS_FATAL ANY)
install(FILES ${CMAKE_BINARY_DIR}/changelog.gz DESTINATION ${CMAKE_INSTALL_DOCDIR})
install(FILES packaging/lintian-overrides DESTINATION ${CMAKE_INSTALL_DATADIR}/lintian/overrides RENAME blindnav)
install(FILES README.md DESTINATION ${CMAKE_INSTALL_DOCDIR})
# `make deb` builds only what the package holds; cpack then installs without building everything.
set(CMAKE_SKIP_INSTALL_ALL_DEPENDENCY ON)
include(CPack)
