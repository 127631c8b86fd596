# libFuzzer targets, one for every reader a user's file reaches: BVH (parse,
# build, write, read again), the keyframe request, the project file, the
# character importer (assimp: FBX, glTF, COLLADA) and the model file. Each harness and the few torch-free sources it needs are built
# with clang++ (libFuzzer + ASan/UBSan): as ordinary targets with
# MOFA_FUZZ=ON and clang as the project's compiler, else by a custom command
# whenever clang++ is on the system, so the default (GCC) build is fuzzed
# too. ctest runs each for 20 s under the label `fuzz`, seeded with the
# fixtures and the inputs that once crashed (regressions/NAME); new inputs go
# to NAME_corpus/ in this build directory, crashes to NAME-crash-* next to
# it. Longer runs: scripts/fuzz.sh MINUTES.

set(MOFA_FUZZ_FLAGS -g -O1 -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=undefined)
if(NOT (MOFA_FUZZ AND CMAKE_CXX_COMPILER_ID MATCHES "Clang"))
  if(MOFA_FUZZ)
    message(WARNING "MOFA_FUZZ=ON needs clang as the C++ compiler (CMAKE_CXX_COMPILER=clang++); "
                    "falling back to building the fuzzers with clang++ if it is installed")
  endif()
  find_program(MOFA_CLANGXX NAMES clang++ clang++-18 clang++-17 clang++-16 clang++-15 clang++-14)
  if(NOT MOFA_CLANGXX)
    message(STATUS "fuzzers: not built (no clang++ found)")
    return()
  endif()
  message(STATUS "fuzzers: built with ${MOFA_CLANGXX}")
endif()

get_target_property(glm_includes glm::glm INTERFACE_INCLUDE_DIRECTORIES)
set(MOFA_FUZZ_INCLUDES ${CMAKE_SOURCE_DIR}/core ${CMAKE_CURRENT_SOURCE_DIR})
if(glm_includes)
  list(APPEND MOFA_FUZZ_INCLUDES ${glm_includes})
endif()

# mofa_fuzzer(NAME MAX_LEN N SOURCES files... SEEDS dirs... [DICT file] [LIBS names...] [NO_LEAK_CHECK])
function(mofa_fuzzer name)
  cmake_parse_arguments(F "NO_LEAK_CHECK" "MAX_LEN;DICT" "SOURCES;SEEDS;LIBS" ${ARGN})
  set(libs)
  foreach(lib IN LISTS F_LIBS)
    list(APPEND libs -l${lib})
  endforeach()
  list(TRANSFORM F_SOURCES PREPEND ${CMAKE_SOURCE_DIR}/)
  set(sources ${CMAKE_CURRENT_SOURCE_DIR}/${name}_fuzz.cpp ${F_SOURCES})
  set(defines MOFA_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
  if(MOFA_FUZZ AND CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    add_executable(${name}_fuzz ${sources})
    target_include_directories(${name}_fuzz PRIVATE ${MOFA_FUZZ_INCLUDES})
    target_compile_definitions(${name}_fuzz PRIVATE ${defines})
    target_compile_options(${name}_fuzz PRIVATE ${MOFA_FUZZ_FLAGS})
    target_link_options(${name}_fuzz PRIVATE ${MOFA_FUZZ_FLAGS})
    target_link_libraries(${name}_fuzz PRIVATE ${F_LIBS})
    set(fuzzer $<TARGET_FILE:${name}_fuzz>)
    set(target ${name}_fuzz)
  else()
    set(fuzzer ${CMAKE_CURRENT_BINARY_DIR}/${name}_fuzz)
    set(flags)
    foreach(dir IN LISTS MOFA_FUZZ_INCLUDES)
      list(APPEND flags -I${dir})
    endforeach()
    # What the sources include, so the command reruns when a header changes.
    file(GLOB_RECURSE headers CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/core/*.h
         ${CMAKE_CURRENT_SOURCE_DIR}/*.h)
    add_custom_command(
      OUTPUT ${fuzzer}
      COMMAND ${MOFA_CLANGXX} -std=c++17 -Wall -Wextra -Werror -Wno-unused-parameter ${MOFA_FUZZ_FLAGS} ${flags}
              -D${defines} ${sources} ${libs} -o ${fuzzer}
      DEPENDS ${sources} ${headers}
      COMMENT "Building the ${name} fuzzer with clang++ (libFuzzer + ASan/UBSan)"
      VERBATIM)
    add_custom_target(${name}_fuzz_clang ALL DEPENDS ${fuzzer})
    set(target ${name}_fuzz_clang)
  endif()
  set(corpus ${CMAKE_CURRENT_BINARY_DIR}/${name}_corpus)
  file(MAKE_DIRECTORY ${corpus})
  set(seeds)
  foreach(dir IN LISTS F_SEEDS)
    list(APPEND seeds ${CMAKE_SOURCE_DIR}/${dir})
  endforeach()
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/regressions/${name})
    list(APPEND seeds ${CMAKE_CURRENT_SOURCE_DIR}/regressions/${name})
  endif()
  set(dict)
  if(F_DICT)
    set(dict -dict=${CMAKE_CURRENT_SOURCE_DIR}/${F_DICT})
  endif()
  # `ctest -L fuzz` right after building only test_core must still work, so
  # building the fuzzer is a fixture of its smoke run.
  add_test(NAME ${name}_fuzz_build COMMAND ${CMAKE_COMMAND} --build ${CMAKE_BINARY_DIR} --target ${target})
  set_tests_properties(${name}_fuzz_build PROPERTIES LABELS fuzz FIXTURES_SETUP ${name}_fuzzer TIMEOUT 300)
  add_test(NAME ${name}_fuzz_smoke
    COMMAND ${fuzzer} -max_total_time=20 -rss_limit_mb=2048 -timeout=10 -max_len=${F_MAX_LEN} ${dict}
            -artifact_prefix=${CMAKE_CURRENT_BINARY_DIR}/${name}- -print_final_stats=1 ${corpus} ${seeds})
  set_tests_properties(${name}_fuzz_smoke PROPERTIES LABELS fuzz FIXTURES_REQUIRED ${name}_fuzzer TIMEOUT 120)
  if(F_NO_LEAK_CHECK)
    set_tests_properties(${name}_fuzz_smoke PROPERTIES ENVIRONMENT ASAN_OPTIONS=detect_leaks=0)
  endif()
endfunction()

# A character: the importer and the mannequin a BVH rig gets.
set(MOFA_CHARACTER_SOURCES core/character/character.cpp core/character/import_character.cpp
    core/character/mannequin.cpp core/character/surface_nets.cpp)

mofa_fuzzer(bvh MAX_LEN 65536 DICT bvh.dict
  SOURCES core/bvh/bvh_parse.cpp core/bvh/bvh_build.cpp core/bvh/bvh_write.cpp core/clip/clip.cpp
          core/skeleton/skeleton.cpp core/skeleton/symmetry.cpp core/math/rotation.cpp core/io/file_io.cpp
  SEEDS tests/data/bvh_good tests/data/bvh_bad)
mofa_fuzzer(request MAX_LEN 65536 DICT json.dict
  SOURCES core/model/request_file.cpp core/io/json_fields.cpp core/bvh/bvh_parse.cpp core/bvh/bvh_build.cpp core/bvh/bvh_write.cpp
          core/clip/heading.cpp core/clip/clip.cpp core/io/file_io.cpp core/skeleton/skeleton.cpp
          core/skeleton/symmetry.cpp core/math/rotation.cpp core/retarget/body_groups.cpp core/retarget/joint_map.cpp core/retarget/topology.cpp
  SEEDS tests/fuzz/seeds/request)
mofa_fuzzer(project MAX_LEN 262144 DICT json.dict
  SOURCES core/document/project_file.cpp core/io/json_fields.cpp core/document/document_data.cpp core/document/edits.cpp
          core/path/path_spline.cpp core/model/path_rests.cpp core/model/stand.cpp core/retarget/body_groups.cpp
          core/retarget/joint_map.cpp core/retarget/topology.cpp core/retarget/retarget.cpp
          core/model/generate_request.cpp core/bvh/bvh_parse.cpp core/bvh/bvh_build.cpp core/bvh/bvh_write.cpp
          core/clip/heading.cpp core/clip/foot_lock.cpp core/clip/contacts.cpp core/clip/clip.cpp
          core/io/file_io.cpp core/skeleton/skeleton.cpp core/skeleton/skeleton_json.cpp
          core/skeleton/symmetry.cpp core/math/rotation.cpp ${MOFA_CHARACTER_SOURCES}
  SEEDS tests/data/editor
  LIBS assimp
  NO_LEAK_CHECK)  # a project's "character" reaches assimp (see the character fuzzer)
mofa_fuzzer(character MAX_LEN 131072
  SOURCES ${MOFA_CHARACTER_SOURCES} core/retarget/joint_map.cpp core/retarget/topology.cpp core/retarget/retarget.cpp core/bvh/bvh_parse.cpp
          core/bvh/bvh_build.cpp core/bvh/bvh_write.cpp core/clip/clip.cpp core/io/file_io.cpp
          core/skeleton/skeleton.cpp core/skeleton/symmetry.cpp core/math/rotation.cpp
  SEEDS tests/data/characters
  LIBS assimp
  # assimp 5.2's FBX reader leaks its zlib stream on some broken files (7 KB
  # each, inside the library, not ours): leaks are not what this run hunts.
  NO_LEAK_CHECK)
mofa_fuzzer(model MAX_LEN 65536
  SOURCES core/io/model_file.cpp core/io/crc32.cpp core/io/file_io.cpp
  SEEDS tests/data/models)
