cmake_minimum_required(VERSION 3.22)
project(pagc VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "" FORCE)
endif()

option(PAGC_BUILD_TESTS "Build the GoogleTest suite" ON)
option(PAGC_SANITIZE "Build host code with ASan+UBSan" OFF)

if(PAGC_SANITIZE)
  # Any UBSan finding stops the process (a test fails), as ASan's do.
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
  # For code that must know (GCC defines __SANITIZE_ADDRESS__, clang 14 does not).
  add_compile_definitions(PAGC_ASAN=1)
endif()

# gold links an executable ~4x faster than the default bfd (0.19 s against 0.87 s for test_api),
# and every test and tool links every layer below it. Debian 12's binutils ships it; where the
# toolchain has none (binutils 2.44 deprecates it) the check fails and the default linker is used.
option(PAGC_GOLD_LINKER "Link with gold where the toolchain has it" ON)
if(PAGC_GOLD_LINKER)
  include(CheckLinkerFlag)
  check_linker_flag(CXX "-fuse-ld=gold" PAGC_HAVE_GOLD)
  if(PAGC_HAVE_GOLD)
    add_link_options(-fuse-ld=gold)
  endif()
endif()

find_package(Vulkan REQUIRED)
find_path(VOLK_INCLUDE_DIR volk.h REQUIRED)  # Debian libvulkan-volk-dev ships volk.h/volk.c only
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 CONFIG REQUIRED)
find_program(GLSLANG_VALIDATOR glslangValidator REQUIRED)
find_program(SPIRV_VAL spirv-val REQUIRED)

# Shaders: every shaders/*.comp is compiled, validated and embedded (no hand-kept list).
include(cmake/EmbedShaders.cmake)
pagc_embed_shaders(PAGC_SHADER_SOURCES ${CMAKE_SOURCE_DIR}/shaders)

# One static library per layer, each linking only the layers it may use (docs/ARCHITECTURE.md):
#   pagc_base      errors, logging
#   pagc_engine    Vulkan runtime, embedded shaders            (base)
#   pagc_ops       one class per layer                          (engine)
#   pagc_panorama  the CPU panorama library: geometry, layout, align, resample, writers (base)
#   pagc_network   the network: graph, builder, weights, model, the GPU fusion stage (ops, panorama)
#   pagc           the public API                               (network, panorama)
#   pagc_synthetic, pagc_metrics  synthetic rooms and scores, for the tools (panorama)
# and the tools on top. cmake/CheckLayers.cmake fails the build on an include a layer may not use.
set(PAGC_LAYER_DIRS base engine ops panorama network api synth metrics tools)
foreach(DIR ${PAGC_LAYER_DIRS})
  string(TOUPPER ${DIR} UP)
  file(GLOB_RECURSE PAGC_${UP}_SOURCES CONFIGURE_DEPENDS ${DIR}/*.cpp)
  file(GLOB_RECURSE FILES CONFIGURE_DEPENDS ${DIR}/*.h ${DIR}/*.cpp)
  list(APPEND PAGC_LAYERED_FILES ${FILES})
endforeach()

set(PAGC_LAYER_STAMP ${CMAKE_BINARY_DIR}/generated/layers.ok)
add_custom_command(
  OUTPUT ${PAGC_LAYER_STAMP}
  COMMAND ${CMAKE_COMMAND} -DROOT=${CMAKE_SOURCE_DIR} -DSTAMP=${PAGC_LAYER_STAMP}
          -P ${CMAKE_SOURCE_DIR}/cmake/CheckLayers.cmake
  DEPENDS ${PAGC_LAYERED_FILES} ${CMAKE_SOURCE_DIR}/cmake/CheckLayers.cmake
  COMMENT "Checking that no include goes up a layer"
  VERBATIM)
add_custom_target(pagc_layer_check DEPENDS ${PAGC_LAYER_STAMP})

# Warnings for every layer. Vulkan structs are written VkX x{VK_STRUCTURE_TYPE_X} (the rest
# value-initialised to zero), which -Wextra's missing-field-initializers flags at every one.
set(PAGC_WARNINGS -Wall -Wextra -Wno-unused-parameter -Wno-missing-field-initializers)
function(pagc_layer NAME)
  add_library(${NAME} STATIC ${ARGN})
  target_include_directories(${NAME} PUBLIC
    $<BUILD_INTERFACE:${CMAKE_SOURCE_DIR}>
    $<BUILD_INTERFACE:${CMAKE_BINARY_DIR}/generated>)  # installed: include/pagc (cmake/PagcInstall.cmake)
  target_compile_options(${NAME} PRIVATE ${PAGC_WARNINGS})
  set_target_properties(${NAME} PROPERTIES POSITION_INDEPENDENT_CODE ON)
  add_dependencies(${NAME} pagc_layer_check)
endfunction()

pagc_layer(pagc_base ${PAGC_BASE_SOURCES})
target_link_libraries(pagc_base PUBLIC $<BUILD_INTERFACE:nlohmann_json::nlohmann_json>)  # base/json_integer.h

pagc_layer(pagc_engine ${PAGC_ENGINE_SOURCES} ${PAGC_SHADER_SOURCES})
# Header-only dependencies (volk, Vulkan, Eigen, nlohmann_json) are build-tree usage only: the
# installed public headers (cmake/PagcInstall.cmake) need none of them, so an installed pagc
# exports only what links.
target_include_directories(pagc_engine SYSTEM PUBLIC $<BUILD_INTERFACE:${VOLK_INCLUDE_DIR}>)
target_link_libraries(pagc_engine PUBLIC pagc_base $<BUILD_INTERFACE:Vulkan::Headers> ${CMAKE_DL_LIBS})
target_compile_definitions(pagc_engine PUBLIC VK_NO_PROTOTYPES)

pagc_layer(pagc_ops ${PAGC_OPS_SOURCES})
target_link_libraries(pagc_ops PUBLIC pagc_engine $<BUILD_INTERFACE:Eigen3::Eigen>)

pagc_layer(pagc_panorama ${PAGC_PANORAMA_SOURCES})
target_link_libraries(pagc_panorama PUBLIC pagc_base $<BUILD_INTERFACE:Eigen3::Eigen>
                      $<BUILD_INTERFACE:nlohmann_json::nlohmann_json> ${OpenCV_LIBS})

pagc_layer(pagc_network ${PAGC_NETWORK_SOURCES})
target_link_libraries(pagc_network PUBLIC pagc_ops pagc_panorama $<BUILD_INTERFACE:nlohmann_json::nlohmann_json>)

pagc_layer(pagc ${PAGC_API_SOURCES})
add_library(pagc::pagc ALIAS pagc)
# PRIVATE: an application of pagc::pagc compiles against api/pagc.h alone (the layers below only
# link); the project's own tools and tests link the layers they include themselves.
target_link_libraries(pagc PRIVATE pagc_network pagc_panorama)

pagc_layer(pagc_synthetic ${PAGC_SYNTH_SOURCES})
target_link_libraries(pagc_synthetic PUBLIC pagc_panorama)

pagc_layer(pagc_metrics ${PAGC_METRICS_SOURCES})
target_link_libraries(pagc_metrics PUBLIC pagc_panorama)

add_subdirectory(tools)
include(cmake/PagcInstall.cmake)

if(PAGC_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
