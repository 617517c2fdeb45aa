# entrain_include_root(TARGET SCOPE FOLDER...): the folders' headers become includable from
# TARGET as "FOLDER/file.hpp" and from nothing else, unless a target links TARGET (SCOPE PUBLIC or
# INTERFACE) and so is allowed to.
#
# The sources include each other by their path from the repository root ("dem/core/engine.hpp").
# Making the root itself an include directory would let any folder include any other unnoticed.
# Instead each target gets a root of its own in the build tree, holding a link to each folder it
# owns, so the allowed arrows are exactly the target_link_libraries edges and a wrong include
# fails to compile.
function(entrain_include_root target scope)
  set(root ${CMAKE_BINARY_DIR}/include-roots/${target})
  foreach(folder ${ARGN})
    get_filename_component(parent ${root}/${folder} DIRECTORY)
    file(MAKE_DIRECTORY ${parent})
    if(NOT EXISTS ${root}/${folder})
      file(CREATE_LINK ${PROJECT_SOURCE_DIR}/${folder} ${root}/${folder} SYMBOLIC)
    endif()
  endforeach()
  target_include_directories(${target} ${scope} $<BUILD_INTERFACE:${root}>)
endfunction()

# entrain_part_library(NAME FOLDER SOURCES... [DEPENDS targets...] [PRIVATE_DEPENDS targets...]):
# the static library of one folder, its sources listed by the caller, its headers reachable
# as "FOLDER/..." by itself and by the targets that link it.
function(entrain_part_library name folder)
  cmake_parse_arguments(P "" "" "SOURCES;DEPENDS;PRIVATE_DEPENDS" ${ARGN})
  add_library(${name} STATIC ${P_SOURCES})
  entrain_include_root(${name} PUBLIC ${folder})
  target_link_libraries(${name} PUBLIC ${P_DEPENDS} PRIVATE ${P_PRIVATE_DEPENDS} entrain_warnings)
endfunction()

# entrain_part_headers(NAME FOLDER [DEPENDS targets...]): a header-only folder.
function(entrain_part_headers name folder)
  cmake_parse_arguments(P "" "" "DEPENDS" ${ARGN})
  add_library(${name} INTERFACE)
  entrain_include_root(${name} INTERFACE ${folder})
  target_link_libraries(${name} INTERFACE ${P_DEPENDS})
endfunction()
