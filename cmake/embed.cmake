# Writes a C++ source holding a file's bytes: cmake -DIN=... -DOUT=... -DSYMBOL=... -P embed.cmake
# Used to compile schemes/jia-wang-table3.json into libentrain as the default scheme.
file(READ "${IN}" hex HEX)
string(LENGTH "${hex}" n_hex)
math(EXPR n "${n_hex} / 2")
string(REGEX REPLACE "([0-9a-f][0-9a-f])" "0x\\1," bytes "${hex}")
file(WRITE "${OUT}.tmp"
"// Generated from ${IN} by cmake/embed.cmake; do not edit.\n"
"#include <cstddef>\n"
"#include \"entrain/entrain.h\"\n"
"namespace { const char k_text[] = {${bytes} 0x00}; }\n"
"extern \"C\" const char* ${SYMBOL}(size_t* size) { if (size) *size = ${n}; return k_text; }\n")
execute_process(COMMAND ${CMAKE_COMMAND} -E copy_if_different "${OUT}.tmp" "${OUT}")
file(REMOVE "${OUT}.tmp")
