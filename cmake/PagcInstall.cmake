# cmake --install: the layers' static libraries (pagc links the ones below it), every header of
# base/ engine/ ops/ panorama/ network/ api/ (under include/pagc/, so "api/pagc.h" resolves with include/pagc on the path), the pagc and
# pagc-bench binaries, and a CMake package: find_package(pagc) then link pagc::pagc.
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

set(PAGC_INSTALL_CMAKEDIR ${CMAKE_INSTALL_LIBDIR}/cmake/pagc)

# Headers keep their paths relative to the source root.
file(GLOB_RECURSE PAGC_PUBLIC_HEADERS CONFIGURE_DEPENDS RELATIVE ${CMAKE_SOURCE_DIR}
     base/*.h engine/*.h ops/*.h panorama/*.h network/*.h api/*.h)
foreach(HDR ${PAGC_PUBLIC_HEADERS})
  get_filename_component(DIR ${HDR} DIRECTORY)
  install(FILES ${CMAKE_SOURCE_DIR}/${HDR} DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/pagc/${DIR})
endforeach()

# The generated shader ids (engine/pipeline.h names shaders through them).
install(FILES ${CMAKE_BINARY_DIR}/generated/shaders/shader_ids.h DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/pagc/shaders)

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
