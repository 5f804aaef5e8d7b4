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

file(GLOB_RECURSE PAGC_ENGINE_SOURCES CONFIGURE_DEPENDS engine/*.cpp)
file(GLOB_RECURSE PAGC_OPS_SOURCES CONFIGURE_DEPENDS ops/*.cpp)
file(GLOB_RECURSE PAGC_PIPELINE_SOURCES CONFIGURE_DEPENDS pipeline/*.cpp)

add_library(pagc STATIC ${PAGC_ENGINE_SOURCES} ${PAGC_OPS_SOURCES} ${PAGC_PIPELINE_SOURCES}
            ${PAGC_SHADER_SOURCES})
add_library(pagc::pagc ALIAS pagc)
target_include_directories(pagc PUBLIC
  $<BUILD_INTERFACE:${CMAKE_SOURCE_DIR}>
  $<BUILD_INTERFACE:${CMAKE_BINARY_DIR}/generated>)  # installed: include/pagc (cmake/PagcInstall.cmake)
# volk's header dir is found again by pagcConfig.cmake on the consumer's side.
target_include_directories(pagc SYSTEM PUBLIC $<BUILD_INTERFACE:${VOLK_INCLUDE_DIR}>)
target_link_libraries(pagc PUBLIC Vulkan::Headers Eigen3::Eigen nlohmann_json::nlohmann_json
                      ${OpenCV_LIBS} ${CMAKE_DL_LIBS})
target_compile_definitions(pagc PUBLIC VK_NO_PROTOTYPES)
# Vulkan structs are written VkX x{VK_STRUCTURE_TYPE_X} (the rest value-initialised to zero), which
# -Wextra's missing-field-initializers flags at every one.
target_compile_options(pagc PRIVATE -Wall -Wextra -Wno-unused-parameter -Wno-missing-field-initializers)
set_target_properties(pagc PROPERTIES POSITION_INDEPENDENT_CODE ON)

add_subdirectory(tools)
include(cmake/PagcInstall.cmake)

if(PAGC_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
