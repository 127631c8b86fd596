cmake_minimum_required(VERSION 3.20)
project(mofa_studio CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

option(MOFA_BUILD_EDITOR "Build the editor (needs GLFW, ImGui, OSMesa)" ON)
option(MOFA_SANITIZE "Build with address and undefined-behaviour sanitizers" OFF)
option(MOFA_FUZZ "Build the libFuzzer targets (needs clang)" OFF)
message(STATUS "MOFA_BUILD_EDITOR=${MOFA_BUILD_EDITOR} MOFA_SANITIZE=${MOFA_SANITIZE} MOFA_FUZZ=${MOFA_FUZZ} CMAKE_BUILD_TYPE=${CMAKE_BUILD_TYPE}")

add_compile_options(-Wall -Wextra -Werror -Wno-unused-parameter)
if(MOFA_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(Torch REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(glm REQUIRED)
find_package(GTest REQUIRED)
find_package(TinyGLTF REQUIRED)
find_package(assimp REQUIRED)

# core, in layers, each a library on the ones below it:
#   runtime   what generating and exporting a clip needs
#   offline   the corpus, training and evaluation
#   document  the editor's project (no GL), which the CLI reads too
# and the CLI and the editor on top. cmake/check_layers.cmake ranks the rooms
# inside them; the build fails when an #include runs the wrong way.
set(MOFA_RUNTIME_ROOMS math skeleton clip io bvh retarget diffusion character model export path)
set(MOFA_OFFLINE_ROOMS data train eval)
function(mofa_room_sources out)
  set(all)
  foreach(room ${ARGN})
    file(GLOB s CONFIGURE_DEPENDS core/${room}/*.cpp)
    list(APPEND all ${s})
  endforeach()
  set(${out} ${all} PARENT_SCOPE)
endfunction()
file(GLOB_RECURSE MOFA_LAYER_FILES CONFIGURE_DEPENDS core/*.h core/*.cpp cli/*.h cli/*.cpp editor/*.h editor/*.cpp)
add_custom_command(
  OUTPUT ${CMAKE_BINARY_DIR}/layers.ok
  COMMAND ${CMAKE_COMMAND} -DROOT=${CMAKE_SOURCE_DIR} -DSTAMP=${CMAKE_BINARY_DIR}/layers.ok
          -P ${CMAKE_SOURCE_DIR}/cmake/check_layers.cmake
  DEPENDS ${MOFA_LAYER_FILES} ${CMAKE_SOURCE_DIR}/cmake/check_layers.cmake
  COMMENT "Checking that includes run down the layers")
add_custom_target(mofa_layers DEPENDS ${CMAKE_BINARY_DIR}/layers.ok)

# A layer's sources that use LibTorch go into an object library of their
# own, so only they pay for the precompiled header.
function(mofa_layer name)
  cmake_parse_arguments(L "" "" "ROOMS;TORCH_ROOMS;LINK" ${ARGN})
  mofa_room_sources(sources ${L_ROOMS})
  set(torch_sources ${sources})
  list(JOIN L_TORCH_ROOMS "|" torch_rooms)
  list(FILTER torch_sources INCLUDE REGEX "(_torch\\.cpp$|/core/(${torch_rooms})/)")
  if(torch_sources)
    list(REMOVE_ITEM sources ${torch_sources})
    add_library(${name}_torch OBJECT ${torch_sources})
    target_include_directories(${name}_torch PUBLIC core)
    target_link_libraries(${name}_torch PUBLIC torch glm::glm nlohmann_json::nlohmann_json ${L_LINK})
    # Debian's TorchConfig adds -Wno-* noise; torch headers warn under -Wextra.
    target_compile_options(${name}_torch PRIVATE -Wno-error)
    target_precompile_headers(${name}_torch PRIVATE <torch/torch.h>)
    add_dependencies(${name}_torch mofa_layers)
    list(APPEND sources $<TARGET_OBJECTS:${name}_torch>)
  endif()
  add_library(${name} STATIC ${sources})
  target_include_directories(${name} PUBLIC core)
  target_link_libraries(${name} PUBLIC ${L_LINK})
  target_compile_definitions(${name} PRIVATE MOFA_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
  add_dependencies(${name} mofa_layers)
endfunction()

mofa_layer(mofa_runtime ROOMS ${MOFA_RUNTIME_ROOMS} TORCH_ROOMS model diffusion
  LINK torch glm::glm nlohmann_json::nlohmann_json TinyGLTF::TinyGLTF assimp::assimp)
mofa_layer(mofa_offline ROOMS ${MOFA_OFFLINE_ROOMS} TORCH_ROOMS train LINK mofa_runtime)
mofa_layer(mofa_document ROOMS document LINK mofa_offline)

file(GLOB MOFA_CLI_SOURCES CONFIGURE_DEPENDS cli/*.cpp)
add_executable(mofa ${MOFA_CLI_SOURCES})
target_link_libraries(mofa PRIVATE mofa_document)

# editor: everything but main.cpp in a library the tests link too.
if(MOFA_BUILD_EDITOR)
  find_package(PkgConfig REQUIRED)
  pkg_check_modules(GLFW3 REQUIRED IMPORTED_TARGET glfw3)
  pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET osmesa)
  # Debian's prebuilt Dear ImGui (libimgui-dev, static, with stb through its
  # .pc file): core + the GLFW platform backend. We draw with our own GL 3.3
  # renderer (editor/gl).
  pkg_check_modules(IMGUI REQUIRED IMPORTED_TARGET imgui)
  file(GLOB_RECURSE MOFA_EDITOR_SOURCES CONFIGURE_DEPENDS editor/*.cpp)
  list(REMOVE_ITEM MOFA_EDITOR_SOURCES ${CMAKE_SOURCE_DIR}/editor/main.cpp)
  add_library(mofa_editor_lib STATIC ${MOFA_EDITOR_SOURCES})
  target_include_directories(mofa_editor_lib PUBLIC editor)
  target_link_libraries(mofa_editor_lib PUBLIC mofa_document PkgConfig::IMGUI PkgConfig::GLFW3 PkgConfig::OSMESA)
  add_executable(mofa-editor editor/main.cpp)
  target_link_libraries(mofa-editor PRIVATE mofa_editor_lib)
endif()

enable_testing()
include(GoogleTest)
# One helper registers a test binary with its labels (fast by default; `corpus`
# needs the unpacked data, `torch` builds tensors).
function(mofa_test name label)
  file(GLOB srcs CONFIGURE_DEPENDS ${ARGN})
  if(NOT srcs)
    return()
  endif()
  add_executable(${name} ${srcs})
  target_link_libraries(${name} PRIVATE mofa_document GTest::gtest GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE
    MOFA_TEST_DATA="${CMAKE_SOURCE_DIR}/tests/data"
    MOFA_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
  gtest_discover_tests(${name} PROPERTIES LABELS ${label} DISCOVERY_TIMEOUT 60)
endfunction()
mofa_test(test_core core tests/core/*.cpp)
mofa_test(test_torch torch tests/torch/*.cpp)
mofa_test(test_corpus corpus tests/corpus/*.cpp)
mofa_test(test_export export tests/export/*.cpp)  # runs gltf-validator and Blender
if(TARGET test_torch)
  target_compile_options(test_torch PRIVATE -Wno-error)
  target_precompile_headers(test_torch PRIVATE <torch/torch.h>)
endif()

if(MOFA_BUILD_EDITOR)
  mofa_test(test_editor editor tests/editor/*.cpp)
  if(TARGET test_editor)
    target_link_libraries(test_editor PRIVATE mofa_editor_lib)
    target_compile_options(test_editor PRIVATE -Wno-error)  # generation_test includes torch
    target_precompile_headers(test_editor REUSE_FROM test_torch)
  endif()
  # Golden images of the headless editor (label `screenshot`).
  mofa_test(test_screenshot screenshot tests/screenshot/*.cpp)
  if(TARGET test_screenshot)
    target_link_libraries(test_screenshot PRIVATE mofa_editor_lib)
    target_compile_definitions(test_screenshot PRIVATE
      MOFA_EDITOR_BIN="$<TARGET_FILE:mofa-editor>"
      MOFA_GOLDEN_DIR="${CMAKE_SOURCE_DIR}/tests/golden")
    add_dependencies(test_screenshot mofa-editor)
  endif()
endif()

# The layer check itself: this tree passes, a tree made to break it fails
# naming both wrong includes.
add_test(NAME layers.this_tree COMMAND ${CMAKE_COMMAND} -DROOT=${CMAKE_SOURCE_DIR} -P ${CMAKE_SOURCE_DIR}/cmake/check_layers.cmake)
add_test(NAME layers.wrong_way_refused
  COMMAND ${CMAKE_COMMAND} -DROOT=${CMAKE_SOURCE_DIR}/tests/data/layers_bad -P ${CMAKE_SOURCE_DIR}/cmake/check_layers.cmake)
set_tests_properties(layers.this_tree layers.wrong_way_refused PROPERTIES LABELS core)
set_tests_properties(layers.wrong_way_refused PROPERTIES
  PASS_REGULAR_EXPRESSION "core/eval/reaches_sideways.cpp: #include \"train/trainer.h\".*core/model/reaches_up.cpp: #include \"data/windows.h\"")

add_subdirectory(tests/fuzz)
add_subdirectory(tests/blender)  # the Blender add-on (tools/blender), label blender
