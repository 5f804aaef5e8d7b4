# cmake -DROOT=<source dir> -DSTAMP=<file> -P CheckLayers.cmake (run by the build before any layer compiles)
# Each layer is a top-level folder and a library; a file may include headers of its own layer and
# of the layers listed after it below, nothing else (the same edges the CMake targets link).
# Fails (and so fails the build) naming every include a layer may not use.
#   base      errors, logging
#   engine    Vulkan runtime
#   ops       one class per layer
#   panorama  the CPU panorama library: geometry, layout decoding, align, resample, writers;
#             needs nothing of the engine
#   network   graph, builder, weights, model, the GPU fusion stage (which decodes the layout
#             with the panorama library's geometry)
#   api       the public API (pagc::Engine, pagc::Model)
#   synth     synthetic rooms (pagc-synth, training data)
#   metrics   depth, layout and segmentation scores
#   tools     the command-line programs
set(LAYERS base engine ops panorama network api synth metrics tools)
set(USES_base "")
set(USES_engine base)
set(USES_ops engine base)
set(USES_panorama base)
set(USES_network panorama ops engine base)
set(USES_api network panorama ops engine base)
set(USES_synth panorama base)
set(USES_metrics panorama base)
set(USES_tools api synth metrics network panorama ops engine base)

set(BAD "")
foreach(LAYER ${LAYERS})
  set(FORBIDDEN ${LAYERS})
  list(REMOVE_ITEM FORBIDDEN ${LAYER} ${USES_${LAYER}})
  if(NOT FORBIDDEN)
    continue()
  endif()
  string(REPLACE ";" "|" FORBIDDEN_RE "${FORBIDDEN}")
  file(GLOB_RECURSE FILES ${ROOT}/${LAYER}/*.h ${ROOT}/${LAYER}/*.cpp)
  foreach(F ${FILES})
    file(STRINGS ${F} HITS REGEX "^#include \"(${FORBIDDEN_RE})/")
    foreach(H ${HITS})
      file(RELATIVE_PATH REL ${ROOT} ${F})
      string(REGEX REPLACE "^#include \"([a-z]+)/.*" "\\1" TO "${H}")
      string(APPEND BAD "  ${REL}: ${H} (layer ${LAYER} may not use layer ${TO})\n")
    endforeach()
  endforeach()
endforeach()
if(BAD)
  message(FATAL_ERROR "includes across the layers (docs/ARCHITECTURE.md, layers):\n${BAD}")
endif()
file(WRITE ${STAMP} "layers ok\n")
