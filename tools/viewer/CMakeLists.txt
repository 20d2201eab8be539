# The browser viewer of `gtamp view`: npm ci (pinned by package-lock.json) and esbuild bundle
# src/ into one script, gtamp-viewer.js, next to the gtamp binary; gtamp inlines it in each page.
option(GTAMP_VIEWER "Build the viewer bundle of gtamp view (needs node and npm)" ON)
if(NOT GTAMP_VIEWER)
  return()
endif()
find_program(GTAMP_NPM npm)
find_program(GTAMP_NODE node)
if(NOT GTAMP_NPM OR NOT GTAMP_NODE)
  message(FATAL_ERROR "gtamp view needs node and npm (tools/install-deps.sh installs them), or configure with -DGTAMP_VIEWER=OFF")
endif()

set(work ${CMAKE_CURRENT_BINARY_DIR})
set(bundle ${PROJECT_BINARY_DIR}/tools/gtamp-viewer.js PARENT_SCOPE)
set(bundle ${PROJECT_BINARY_DIR}/tools/gtamp-viewer.js)
file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*)

# node_modules live in the build tree; esbuild finds them through NODE_PATH.
add_custom_command(
  OUTPUT ${work}/node_modules/.package-lock.json
  COMMAND ${CMAKE_COMMAND} -E copy ${CMAKE_CURRENT_SOURCE_DIR}/package.json ${CMAKE_CURRENT_SOURCE_DIR}/package-lock.json ${work}
  COMMAND ${GTAMP_NPM} ci --no-audit --no-fund --loglevel=error
  WORKING_DIRECTORY ${work}
  DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/package.json ${CMAKE_CURRENT_SOURCE_DIR}/package-lock.json
  COMMENT "npm ci (viewer)")
add_custom_command(
  OUTPUT ${bundle}
  COMMAND ${CMAKE_COMMAND} -E env NODE_PATH=${work}/node_modules
          ${work}/node_modules/.bin/esbuild ${CMAKE_CURRENT_SOURCE_DIR}/src/main.js --bundle --minify --format=iife
          --target=es2020 --loader:.css=text --log-level=warning --outfile=${bundle}
  DEPENDS ${work}/node_modules/.package-lock.json ${sources}
  COMMENT "esbuild gtamp-viewer.js")
add_custom_target(gtamp_viewer ALL DEPENDS ${bundle})
