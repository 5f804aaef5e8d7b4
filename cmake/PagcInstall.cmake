# cmake --install: the layers' static libraries (pagc links the ones below it), the public headers
# (under include/pagc/, so "api/pagc.h" resolves with include/pagc on the path), the pagc,
# pagc-bench and pagc-synth binaries, and a CMake package: find_package(pagc) then link pagc::pagc.
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

set(PAGC_INSTALL_CMAKEDIR ${CMAKE_INSTALL_LIBDIR}/cmake/pagc)

# The public API: api/pagc.h, api/metric_scale.h and the standard-library-only headers they
# include. Nothing of engine/, ops/, network/ or api/internal/, and no header that needs Vulkan,
# volk, Eigen, nlohmann_json or OpenCV (tests/test_install_consumer.cpp checks the installed tree).
# Paths stay relative to the source root.
set(PAGC_PUBLIC_HEADERS
    api/pagc.h
    api/metric_scale.h
    base/dispatch_record.h
    base/error.h
    panorama/image_input.h
    panorama/geometry/background_depth_options.h
    panorama/geometry/fusion_mode.h
    panorama/geometry/layout_decode_options.h
    panorama/result.h)
foreach(HDR ${PAGC_PUBLIC_HEADERS})
  get_filename_component(DIR ${HDR} DIRECTORY)
  install(FILES ${CMAKE_SOURCE_DIR}/${HDR} DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/pagc/${DIR})
endforeach()

install(TARGETS pagc_base pagc_engine pagc_ops pagc_panorama pagc_network pagc EXPORT pagcTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/pagc)
install(TARGETS pagc_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
foreach(TOOL pagc_bench pagc_synth)
  if(TARGET ${TOOL})
    install(TARGETS ${TOOL} RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
  endif()
endforeach()

install(EXPORT pagcTargets NAMESPACE pagc:: FILE pagcTargets.cmake
        DESTINATION ${PAGC_INSTALL_CMAKEDIR})
configure_package_config_file(${CMAKE_SOURCE_DIR}/cmake/pagcConfig.cmake.in
  ${CMAKE_BINARY_DIR}/pagcConfig.cmake INSTALL_DESTINATION ${PAGC_INSTALL_CMAKEDIR})
write_basic_package_version_file(${CMAKE_BINARY_DIR}/pagcConfigVersion.cmake
  VERSION ${PROJECT_VERSION} COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_BINARY_DIR}/pagcConfig.cmake ${CMAKE_BINARY_DIR}/pagcConfigVersion.cmake
        DESTINATION ${PAGC_INSTALL_CMAKEDIR})
