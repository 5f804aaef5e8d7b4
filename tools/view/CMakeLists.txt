# The files `pagc view` makes its page from, put in ${CMAKE_BINARY_DIR}/share/pagc/viewer, where
# build/bin/pagc looks (<exe>/../share/pagc/viewer; an installed pagc looks in
# <prefix>/share/pagc/viewer, the same layout):
#   viewer.html.in, viewer.js                  copied from here (the project's own code)
#   three/three.core.js, three.module.js, OrbitControls.js, LICENSE
#                                              three.js from the npm registry: `npm ci` on the
#                                              committed package.json + package-lock.json (one
#                                              pinned version) into ${CMAKE_BINARY_DIR}/viewer-npm;
#                                              nothing of three.js is kept in the repository
# Without npm (or with -DPAGC_VIEWER_NPM=OFF) pagc still builds; `pagc view` then stops with an
# error naming the missing three.js file. docs/VIEWER.md.
include(GNUInstallDirs)

option(PAGC_VIEWER_NPM "Fetch three.js from the npm registry for `pagc view`" ON)
find_program(PAGC_NPM npm)

set(PAGC_VIEWER_OUT ${CMAKE_BINARY_DIR}/share/pagc/viewer)
set(PAGC_VIEWER_NPM_DIR ${CMAKE_BINARY_DIR}/viewer-npm)

set(viewer_files)
foreach(f viewer.html.in viewer.js)
  add_custom_command(OUTPUT ${PAGC_VIEWER_OUT}/${f}
    COMMAND ${CMAKE_COMMAND} -E copy ${CMAKE_CURRENT_SOURCE_DIR}/${f} ${PAGC_VIEWER_OUT}/${f}
    DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${f}
    COMMENT "pagc view: ${f}")
  list(APPEND viewer_files ${PAGC_VIEWER_OUT}/${f})
endforeach()

if(PAGC_VIEWER_NPM AND PAGC_NPM)
  set(three ${PAGC_VIEWER_NPM_DIR}/node_modules/three)
  set(three_out ${PAGC_VIEWER_OUT}/three)
  set(three_files ${three_out}/three.core.js ${three_out}/three.module.js ${three_out}/OrbitControls.js
      ${three_out}/LICENSE)
  # npm ci installs exactly the lock file's versions (with their integrity hashes) and fails when
  # package.json and the lock disagree; --ignore-scripts: nothing of the package runs at install.
  add_custom_command(OUTPUT ${three_files}
    COMMAND ${CMAKE_COMMAND} -E make_directory ${PAGC_VIEWER_NPM_DIR} ${three_out}
    COMMAND ${CMAKE_COMMAND} -E copy ${CMAKE_CURRENT_SOURCE_DIR}/package.json
            ${CMAKE_CURRENT_SOURCE_DIR}/package-lock.json ${PAGC_VIEWER_NPM_DIR}
    COMMAND ${PAGC_NPM} ci --prefix ${PAGC_VIEWER_NPM_DIR} --prefer-offline --no-audit --no-fund
            --ignore-scripts --loglevel=error
    COMMAND ${CMAKE_COMMAND} -E copy ${three}/build/three.core.js ${three}/build/three.module.js
            ${three}/examples/jsm/controls/OrbitControls.js ${three}/LICENSE ${three_out}
    DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/package.json ${CMAKE_CURRENT_SOURCE_DIR}/package-lock.json
    COMMENT "pagc view: npm ci (three.js from the npm registry)"
    VERBATIM)
  list(APPEND viewer_files ${three_files})
  message(STATUS "pagc view: three.js from npm (${PAGC_NPM}) at build time")
elseif(NOT PAGC_NPM)
  message(WARNING "pagc view: npm not found, so three.js is not fetched and `pagc view` will stop with "
                  "an error naming the missing file. Install npm (Debian: apt-get install npm) and re-run cmake.")
else()
  message(STATUS "pagc view: PAGC_VIEWER_NPM=OFF, three.js not fetched; `pagc view` will not work")
endif()

add_custom_target(pagc_viewer_assets ALL DEPENDS ${viewer_files})

# cmake --install: <prefix>/share/pagc/viewer beside <prefix>/bin/pagc.
# OPTIONAL: a build of other targets only (no viewer files yet) still installs.
install(DIRECTORY ${PAGC_VIEWER_OUT} DESTINATION ${CMAKE_INSTALL_DATADIR}/pagc OPTIONAL)
