# libFuzzer targets: see issue 8 (BVH parser).
#
# The BVH parser builds alone (GLM headers, no LibTorch), so the fuzzer is the
# harness plus core/bvh/bvh_parse.cpp. Two ways to get it:
#  - MOFA_FUZZ=ON with clang as the project's compiler: an ordinary target.
#  - otherwise, whenever clang++ is on the system: a custom command builds the
#    same binary with clang++, so the default (GCC) build is fuzzed too.
# Either way ctest runs a bounded smoke run under the label `fuzz`, seeded with
# the good and bad BVH fixtures; new inputs go to bvh_corpus/ in this build
# directory, crashes to crash-* next to it.

set(MOFA_BVH_FUZZ_SOURCES
  ${CMAKE_CURRENT_SOURCE_DIR}/bvh_fuzz.cpp
  ${CMAKE_SOURCE_DIR}/core/bvh/bvh_parse.cpp)
# What bvh_parse.cpp includes, so the custom command rebuilds when they change.
set(MOFA_BVH_FUZZ_HEADERS
  ${CMAKE_SOURCE_DIR}/core/bvh/bvh.h
  ${CMAKE_SOURCE_DIR}/core/clip/clip.h
  ${CMAKE_SOURCE_DIR}/core/skeleton/skeleton.h
  ${CMAKE_SOURCE_DIR}/core/math/rotation.h)
set(MOFA_FUZZ_FLAGS -g -O1 -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=undefined)

unset(MOFA_BVH_FUZZER)
if(MOFA_FUZZ AND CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  add_executable(bvh_fuzz ${MOFA_BVH_FUZZ_SOURCES})
  target_include_directories(bvh_fuzz PRIVATE ${CMAKE_SOURCE_DIR}/core)
  target_link_libraries(bvh_fuzz PRIVATE glm::glm)
  target_compile_options(bvh_fuzz PRIVATE ${MOFA_FUZZ_FLAGS})
  target_link_options(bvh_fuzz PRIVATE ${MOFA_FUZZ_FLAGS})
  set(MOFA_BVH_FUZZER $<TARGET_FILE:bvh_fuzz>)
  set(MOFA_BVH_FUZZ_TARGET bvh_fuzz)
elseif(MOFA_FUZZ)
  message(WARNING "MOFA_FUZZ=ON needs clang as the C++ compiler (CMAKE_CXX_COMPILER=clang++); "
                  "falling back to building the fuzzer with clang++ if it is installed")
endif()

if(NOT DEFINED MOFA_BVH_FUZZER)
  find_program(MOFA_CLANGXX NAMES clang++ clang++-18 clang++-17 clang++-16 clang++-15 clang++-14)
  if(MOFA_CLANGXX)
    message(STATUS "BVH fuzzer: built with ${MOFA_CLANGXX}")
    get_target_property(glm_includes glm::glm INTERFACE_INCLUDE_DIRECTORIES)
    set(include_flags -I${CMAKE_SOURCE_DIR}/core)
    if(glm_includes)
      foreach(dir IN LISTS glm_includes)
        list(APPEND include_flags -I${dir})
      endforeach()
    endif()
    set(fuzzer ${CMAKE_CURRENT_BINARY_DIR}/bvh_fuzz)
    add_custom_command(
      OUTPUT ${fuzzer}
      COMMAND ${MOFA_CLANGXX} -std=c++17 -Wall -Wextra -Werror -Wno-unused-parameter ${MOFA_FUZZ_FLAGS}
              ${include_flags} ${MOFA_BVH_FUZZ_SOURCES} -o ${fuzzer}
      DEPENDS ${MOFA_BVH_FUZZ_SOURCES} ${MOFA_BVH_FUZZ_HEADERS}
      COMMENT "Building the BVH fuzzer with clang++ (libFuzzer + ASan/UBSan)"
      VERBATIM)
    add_custom_target(bvh_fuzz_clang ALL DEPENDS ${fuzzer})
    set(MOFA_BVH_FUZZER ${fuzzer})
    set(MOFA_BVH_FUZZ_TARGET bvh_fuzz_clang)
  else()
    message(STATUS "BVH fuzzer: not built (no clang++ found)")
  endif()
endif()

if(DEFINED MOFA_BVH_FUZZER)
  set(corpus ${CMAKE_CURRENT_BINARY_DIR}/bvh_corpus)
  file(MAKE_DIRECTORY ${corpus})
  # `ctest -L fuzz` right after building only test_core must still work, so
  # building the fuzzer is a fixture of the smoke run.
  add_test(NAME bvh_fuzz_build COMMAND ${CMAKE_COMMAND} --build ${CMAKE_BINARY_DIR} --target ${MOFA_BVH_FUZZ_TARGET})
  set_tests_properties(bvh_fuzz_build PROPERTIES LABELS fuzz FIXTURES_SETUP bvh_fuzzer TIMEOUT 300)
  add_test(NAME bvh_fuzz_smoke
    COMMAND ${MOFA_BVH_FUZZER} -max_total_time=20 -rss_limit_mb=2048 -timeout=10 -max_len=65536
            -dict=${CMAKE_CURRENT_SOURCE_DIR}/bvh.dict -artifact_prefix=${CMAKE_CURRENT_BINARY_DIR}/
            -print_final_stats=1
            ${corpus} ${CMAKE_SOURCE_DIR}/tests/data/bvh_good ${CMAKE_SOURCE_DIR}/tests/data/bvh_bad)
  set_tests_properties(bvh_fuzz_smoke PROPERTIES LABELS fuzz FIXTURES_REQUIRED bvh_fuzzer TIMEOUT 120)
endif()
