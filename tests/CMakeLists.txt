find_package(GTest REQUIRED)
include(GoogleTest)
# Each part of entrain keeps its tests in its own folder.
foreach(part runtime dem experiment calibrate hard)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${part}/CMakeLists.txt)
    add_subdirectory(${part})
  endif()
endforeach()
