# `cpack` in the build tree makes brake-gateway_VERSION_ARCH.deb: binaries,
# unit, default configuration (a conffile), and a postinst creating the user.
set(CPACK_GENERATOR DEB)
set(CPACK_PACKAGE_NAME brake-gateway)
set(CPACK_PACKAGE_CONTACT "brake-gateway developers <brake-gateway@example.org>")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "${PROJECT_DESCRIPTION}")
# The extended description under the summary's synopsis (lintian wants both).
set(CPACK_DEBIAN_PACKAGE_DESCRIPTION "brake-gatewayd is a real-time SocketCAN gateway for metro train brakes: the
master EBCU's braking-force management with deceleration control (a beta
estimator, its delay, dead zone and anti-skid rule), supervision of the
deceleration, of every bogie and of the load reading, and a holding brake.
It runs as a hardened systemd service with a fixed-period SCHED_FIFO loop.
The package also holds brakectl, which decodes candump output with E2E
checks, the protocol's DBC, and brake-plant and brake-sim, the train model
on CAN and in lockstep.")
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_SECTION misc)
set(CPACK_STRIP_FILES ON)
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
set(CPACK_DEBIAN_PACKAGE_DEPENDS "systemd")
set(CPACK_DEBIAN_PACKAGE_RECOMMENDS "can-utils")
set(CPACK_DEBIAN_PACKAGE_CONTROL_EXTRA
    ${PROJECT_SOURCE_DIR}/systemd/postinst ${PROJECT_SOURCE_DIR}/systemd/prerm ${PROJECT_SOURCE_DIR}/systemd/postrm
    ${PROJECT_SOURCE_DIR}/systemd/conffiles)
set(CPACK_DEBIAN_PACKAGE_CONTROL_STRICT_PERMISSION ON)
include(CPack)
