# Writes OUT: the lists of known deviations (tests/expected_*.json, given in FILES, separated by |) as a C++
# table, so that a binary built or installed anywhere has the same defaults (app/builtin_lists.h).
set(body "// Generated from tests/expected_*.json by embed_lists.cmake. Do not edit.\n")
string(APPEND body "#include \"builtin_lists.h\"\n#include <cstring>\nnamespace lightlab::app {\n")
string(APPEND body "const char* builtinList(std::string_view file) {\n")
string(REPLACE "|" ";" FILES "${FILES}")
foreach(f IN LISTS FILES)
  get_filename_component(name ${f} NAME)
  file(READ ${f} text)
  string(APPEND body "  if (file == \"${name}\") return R\"LLLIST(${text})LLLIST\";\n")
endforeach()
string(APPEND body "  return nullptr;\n}\n}  // namespace lightlab::app\n")
file(WRITE ${OUT}.tmp "${body}")
file(COPY_FILE ${OUT}.tmp ${OUT} ONLY_IF_DIFFERENT)
