# `cmake --install` and the Debian package (CPack DEB): binaries, default configuration in
# /etc/affordanced/, the systemd unit, the udev rule for the Kinect and its sysusers group.
include(GNUInstallDirs)
if(TARGET affordanced)
  install(TARGETS affordanced affordance RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endif()
# Absolute /etc and /lib paths: that is where systemd and udev look, whatever the prefix.
install(FILES ${PROJECT_SOURCE_DIR}/config/affordanced.yaml DESTINATION /etc/affordanced)
install(FILES affordanced.service DESTINATION /lib/systemd/system)
install(FILES 60-affordance-kinect.rules DESTINATION /lib/udev/rules.d)
install(FILES sysusers-affordance.conf DESTINATION /usr/lib/sysusers.d RENAME affordance.conf)
install(FILES ${PROJECT_SOURCE_DIR}/README.md DESTINATION ${CMAKE_INSTALL_DOCDIR})
install(DIRECTORY ${PROJECT_SOURCE_DIR}/tests/data/osd_sample/
        DESTINATION ${CMAKE_INSTALL_DATADIR}/affordance/seed OPTIONAL)

set(CPACK_GENERATOR DEB)
set(CPACK_PACKAGE_NAME affordance)
set(CPACK_PACKAGE_CONTACT "affordance maintainers <affordance@localhost>")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "Instance-based affordance classification daemon")
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
set(CPACK_DEBIAN_PACKAGE_SECTION science)
set(CPACK_DEBIAN_PACKAGE_CONTROL_EXTRA ${CMAKE_CURRENT_SOURCE_DIR}/debian/postinst
    ${CMAKE_CURRENT_SOURCE_DIR}/debian/prerm ${CMAKE_CURRENT_SOURCE_DIR}/debian/conffiles)
set(CPACK_DEBIAN_PACKAGE_CONTROL_STRICT_PERMISSION ON)
include(CPack)
