# `cmake --install` and the Debian package (CPack DEB): binaries, default configuration in
# /etc/affordanced/, the systemd unit, the udev rule for the Kinect and its sysusers group.
include(GNUInstallDirs)
if(TARGET affordanced)
  install(TARGETS affordanced affordance affordance-admin RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endif()
# The packaged configuration: config/affordanced.yaml with the paths of an installed system (the
# repository's copy names a store and a seed manifest relative to the source tree, which do not
# exist under /etc). The Debian layout (prefix /usr) is the one the unit below assumes.
set(AFFORDANCE_PACKAGED_SEED /usr/share/affordance/seed/manifest.csv)
set(AFFORDANCE_PACKAGED_STORE /var/lib/affordanced/affordance.db)
file(READ ${PROJECT_SOURCE_DIR}/config/affordanced.yaml AFFORDANCE_YAML)
string(REGEX REPLACE "\nseed_manifest: [^ \n]*" "\nseed_manifest: ${AFFORDANCE_PACKAGED_SEED}"
                     AFFORDANCE_YAML "${AFFORDANCE_YAML}")
string(REGEX REPLACE "\nstore: [^ \n]*" "\nstore: ${AFFORDANCE_PACKAGED_STORE}" AFFORDANCE_YAML
                     "${AFFORDANCE_YAML}")
if(NOT AFFORDANCE_YAML MATCHES "\nseed_manifest: ${AFFORDANCE_PACKAGED_SEED}"
   OR NOT AFFORDANCE_YAML MATCHES "\nstore: ${AFFORDANCE_PACKAGED_STORE}")
  message(FATAL_ERROR "deploy: config/affordanced.yaml has no top-level store:/seed_manifest: line")
endif()
file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/affordanced.yaml "${AFFORDANCE_YAML}")
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS
                                       ${PROJECT_SOURCE_DIR}/config/affordanced.yaml)

# Absolute /etc and /lib paths: that is where systemd and udev look, whatever the prefix.
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/affordanced.yaml DESTINATION /etc/affordanced)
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
