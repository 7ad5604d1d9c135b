add_subdirectory(control)
add_subdirectory(gateway)
add_subdirectory(config)
add_subdirectory(socketcan)
