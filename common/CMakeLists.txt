# entrain_common: header-only pieces several parts share (JSON field helpers, allowed ranges,
# constants, the string hash). Depends on nlohmann-json only.
find_package(nlohmann_json 3 REQUIRED)
add_library(entrain_common INTERFACE)
add_library(entrain::common ALIAS entrain_common)
target_include_directories(entrain_common INTERFACE ${PROJECT_SOURCE_DIR})
target_link_libraries(entrain_common INTERFACE nlohmann_json::nlohmann_json)
