# One library per module; each names exactly what it depends on.
add_subdirectory(common)
add_subdirectory(camera)
add_subdirectory(io)
add_subdirectory(eval)
add_subdirectory(geometry)
add_subdirectory(sim)
