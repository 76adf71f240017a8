# cmake -DIN=pbi.idl -DOUT=header.hpp -P embed_idl.cmake: the file's bytes as a C++ array,
# so that the text is exact whatever it contains.
file(READ ${IN} hex HEX)
string(LENGTH "${hex}" n)
math(EXPR bytes "${n} / 2")
string(REGEX REPLACE "([0-9a-f][0-9a-f])" "'\\\\x\\1'," body "${hex}")
file(WRITE ${OUT} "// Generated from ${IN}; do not edit.\n#pragma once\n#include <cstddef>\nnamespace pbi::record::gen {\ninline constexpr char kPbiIdl[] = {${body} '\\0'};\ninline constexpr std::size_t kPbiIdlSize = ${bytes};\n}\n")
