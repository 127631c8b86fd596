# Fails when an #include runs the wrong way between the project's rooms.
# Run by the build (CMakeLists.txt, target mofa_layers) on every change of a
# source, and by tests/layers on a tree made to break the rule.
#   cmake -DROOT=<tree> [-DSTAMP=<file>] -P check_layers.cmake
# A room is a folder of core/ (or cli, editor); each has a rank, and a file
# may include only rooms of a lower rank (its own room too): arrows run down,
# never sideways or up. editor/gl, render and viewport are the editor's.
set(ranks
  math 0 diffusion 0
  skeleton 1
  io 2 clip 2
  bvh 3 retarget 3
  character 4 model 4
  export 5 path 5
  # offline: the corpus, training, evaluation (CMakeLists.txt mofa_offline)
  data 6
  train 7 eval 7
  document 8
  cli 9 editor 9)

function(rank_of room out)
  list(FIND ranks ${room} i)
  if(i LESS 0)
    set(${out} -1 PARENT_SCOPE)
  else()
    math(EXPR j "${i} + 1")
    list(GET ranks ${j} r)
    set(${out} ${r} PARENT_SCOPE)
  endif()
endfunction()

file(GLOB_RECURSE files RELATIVE ${ROOT} ${ROOT}/core/*.h ${ROOT}/core/*.cpp ${ROOT}/cli/*.h ${ROOT}/cli/*.cpp
     ${ROOT}/editor/*.h ${ROOT}/editor/*.cpp)
set(wrong)
foreach(f ${files})
  if(f MATCHES "^core/([a-z_]+)/")
    set(room ${CMAKE_MATCH_1})
  elseif(f MATCHES "^([a-z]+)/")
    set(room ${CMAKE_MATCH_1})
  endif()
  rank_of(${room} own)
  if(own LESS 0)
    continue()
  endif()
  file(STRINGS ${ROOT}/${f} includes REGEX "^#include \"[a-z_]+/")
  foreach(line ${includes})
    string(REGEX MATCH "\"([a-z_]+)/" _ "${line}")
    set(to ${CMAKE_MATCH_1})
    if(to MATCHES "^(gl|render|viewport)$")  # the editor's own folders
      set(to editor)
    endif()
    rank_of(${to} r)
    if(NOT to STREQUAL room AND r GREATER_EQUAL own)
      list(APPEND wrong "${f}: ${line} (${room} may include only rooms below it)")
    endif()
  endforeach()
endforeach()
if(wrong)
  list(JOIN wrong "\n  " text)
  message(FATAL_ERROR "layers: includes that run the wrong way:\n  ${text}")
endif()
if(STAMP)
  file(TOUCH ${STAMP})
endif()
