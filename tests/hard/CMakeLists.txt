# The hard-case suite (ctest -L hard): every test registered below carries the label "hard".
add_subdirectory(runtime)
if(ENTRAIN_BUILD_TOOLS)
  add_subdirectory(dem)
  add_subdirectory(experiment)
endif()
