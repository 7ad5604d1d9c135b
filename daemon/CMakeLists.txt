add_subdirectory(socketcan)
