add_subdirectory(g1_demo)
if(TARGET gregfold_headless)
  add_subdirectory(shoulder)
endif()
