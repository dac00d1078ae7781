# Copies one of Quell's IDL files for fastddsgen 2.3, working around two of its limits
# without changing the types (the wire form of an @final struct, XCDR1, carries neither
# member names nor how an array bound was spelt):
#   - a member named like an IDL 4 keyword its grammar reserves (Status.idl's `component`, a
#     CCM keyword idlc accepts) is escaped: `_component` is IDL's escaped identifier, the
#     generated member is still `component`;
#   - an array bound naming a module constant (upper case) (`amplitude[MAX_IMPULSES]`) is scoped
#     (`quell::MAX_IMPULSES`): fastddsgen emits the bare name in definitions outside the
#     namespace, which does not compile.
# Usage: cmake -DIN=src.idl -DOUT=dst.idl -P idl_for_fastddsgen.cmake
file(READ "${IN}" text)
foreach(keyword component home provides uses emits publishes consumes port connector eventtype primarykey)
  string(REGEX REPLACE "([ \t])${keyword}([ \t]*[;[])" "\\1_${keyword}\\2" text "${text}")
endforeach()
string(REGEX REPLACE "\\[([A-Z_][A-Z0-9_]*)\\]" "[quell::\\1]" text "${text}")
file(WRITE "${OUT}" "${text}")
