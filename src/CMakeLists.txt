# Layers, bottom up (see DESIGN.md): version; feel, plant -> config (YAML), control -> sim.
add_subdirectory(version)
add_subdirectory(feel)
add_subdirectory(control)
add_subdirectory(plant)
add_subdirectory(config)
add_subdirectory(sim)
add_subdirectory(lcm)
add_subdirectory(can)
