# entrain_common: header-only pieces several parts share (JSON field helpers, allowed ranges,
# constants, the string hash). Depends on nlohmann-json only.
find_package(nlohmann_json 3 REQUIRED)
entrain_part_headers(entrain_common common DEPENDS nlohmann_json::nlohmann_json)
add_library(entrain::common ALIAS entrain_common)
