# The hard-case suite (ctest -L hard): every test registered below carries the label "hard".
foreach(part runtime dem experiment)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${part}/CMakeLists.txt)
    add_subdirectory(${part})
  endif()
endforeach()
