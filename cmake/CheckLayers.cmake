# cmake -DROOT=<source dir> -DSTAMP=<file> -P CheckLayers.cmake (run by the build before any layer compiles)
# The layers, lowest first; a file may include headers of its own layer and the layers below it,
# never above. Fails (and so fails the build) naming every upward include.
#   base      errors, logging
#   engine    Vulkan runtime
#   ops       one class per layer
#   pipeline  the network, PA-BDR, the panorama library and the public API
#   tools     the command-line programs
set(LAYERS base engine ops pipeline tools)
set(BAD "")
list(LENGTH LAYERS N)
math(EXPR LAST "${N} - 1")
foreach(I RANGE ${LAST})
  list(GET LAYERS ${I} LAYER)
  set(ABOVE "")
  math(EXPR NEXT "${I} + 1")
  if(NEXT LESS_EQUAL LAST)
    foreach(J RANGE ${NEXT} ${LAST})
      list(GET LAYERS ${J} UP)
      list(APPEND ABOVE ${UP})
    endforeach()
  endif()
  if(NOT ABOVE)
    continue()
  endif()
  string(REPLACE ";" "|" ABOVE_RE "${ABOVE}")
  file(GLOB_RECURSE FILES ${ROOT}/${LAYER}/*.h ${ROOT}/${LAYER}/*.cpp)
  foreach(F ${FILES})
    file(STRINGS ${F} HITS REGEX "^#include \"(${ABOVE_RE})/")
    foreach(H ${HITS})
      file(RELATIVE_PATH REL ${ROOT} ${F})
      string(APPEND BAD "  ${REL}: ${H} (layer ${LAYER} may not include a layer above it)\n")
    endforeach()
  endforeach()
endforeach()
if(BAD)
  message(FATAL_ERROR "upward includes (docs/ARCHITECTURE.md, layers):\n${BAD}")
endif()
file(WRITE ${STAMP} "layers ok\n")
