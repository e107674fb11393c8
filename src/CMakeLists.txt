# Layers, bottom up (see DESIGN.md): feel, plant -> config (YAML), control -> sim.
add_subdirectory(feel)
add_subdirectory(control)
add_subdirectory(plant)
add_subdirectory(config)
add_subdirectory(sim)
