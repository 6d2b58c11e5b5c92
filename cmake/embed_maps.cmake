# Writes OUTPUT: the skeleton maps FILES ("|"-separated JSON paths, in the
# order select_skeleton_map prefers them on a tie) as C++ initialisers
# {"NAME.json", R"json(TEXT)json"}, each file verbatim. Run at build time by
# plugin/CMakeLists.txt, so that data/maps/ is the maps' one source.
string(REPLACE "|" ";" files "${FILES}")
set(out "// Generated from data/maps/ at build time by cmake/embed_maps.cmake: edit the JSON files, not this.\n")
foreach(f IN LISTS files)
  file(READ "${f}" text)
  string(FIND "${text}" ")json\"" clash)
  if(NOT clash EQUAL -1)
    message(FATAL_ERROR "${f}: contains )json\", which would end its raw string literal")
  endif()
  get_filename_component(name "${f}" NAME)
  string(APPEND out "{\"${name}\", R\"json(${text})json\"},\n")
endforeach()
# Rewritten only when it changes, so that an unchanged map recompiles nothing.
file(WRITE "${OUTPUT}.new" "${out}")
execute_process(COMMAND ${CMAKE_COMMAND} -E copy_if_different "${OUTPUT}.new" "${OUTPUT}")
file(REMOVE "${OUTPUT}.new")
