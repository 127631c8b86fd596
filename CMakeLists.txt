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

# core: everything without a window. Sources that use LibTorch live in an
# object library of their own so only they pay for the precompiled header.
file(GLOB_RECURSE MOFA_CORE_SOURCES CONFIGURE_DEPENDS core/*.cpp)
set(MOFA_TORCH_SOURCES ${MOFA_CORE_SOURCES})
list(FILTER MOFA_TORCH_SOURCES INCLUDE REGEX "(_torch\\.cpp$|/core/(model|diffusion|train)/)")
list(REMOVE_ITEM MOFA_CORE_SOURCES ${MOFA_TORCH_SOURCES})

add_library(mofa_core_torch OBJECT ${MOFA_TORCH_SOURCES})
target_include_directories(mofa_core_torch PUBLIC core)
target_link_libraries(mofa_core_torch PUBLIC torch glm::glm nlohmann_json::nlohmann_json)
# Debian's TorchConfig adds -Wno-* noise; torch headers warn under -Wextra.
target_compile_options(mofa_core_torch PRIVATE -Wno-error)
target_precompile_headers(mofa_core_torch PRIVATE <torch/torch.h>)

add_library(mofa_core STATIC ${MOFA_CORE_SOURCES} $<TARGET_OBJECTS:mofa_core_torch>)
target_include_directories(mofa_core PUBLIC core)
target_link_libraries(mofa_core PUBLIC torch glm::glm nlohmann_json::nlohmann_json TinyGLTF::TinyGLTF assimp::assimp)
target_compile_definitions(mofa_core PRIVATE MOFA_SOURCE_DIR="${CMAKE_SOURCE_DIR}")

# The editor's document (data, undo, project file, autosave): no GL, so the
# command line reads projects with the same code.
file(GLOB MOFA_DOCUMENT_SOURCES CONFIGURE_DEPENDS editor/document/*.cpp)
add_library(mofa_document STATIC ${MOFA_DOCUMENT_SOURCES})
target_include_directories(mofa_document PUBLIC editor)
target_link_libraries(mofa_document PUBLIC mofa_core)

file(GLOB MOFA_CLI_SOURCES CONFIGURE_DEPENDS cli/*.cpp)
add_executable(mofa ${MOFA_CLI_SOURCES})
target_link_libraries(mofa PRIVATE mofa_core mofa_document)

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
  list(REMOVE_ITEM MOFA_EDITOR_SOURCES ${CMAKE_SOURCE_DIR}/editor/main.cpp ${MOFA_DOCUMENT_SOURCES})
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
  target_link_libraries(${name} PRIVATE mofa_core GTest::gtest GTest::gtest_main)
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

add_subdirectory(tests/fuzz)
