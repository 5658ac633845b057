add_subdirectory(g1_demo)
