# The study page in a real browser: Debian's Chromium driven by playwright-core (npm), headless.
# `npm ci` runs as a CTest fixture in the build tree; nothing is fetched at run time by kinvis.
if(TARGET kinvis_study_tests AND KINVIS_BUILD_RENDER)
  target_compile_definitions(kinvis_study_tests PRIVATE KINVIS_HAVE_RENDER=1)
endif()
if(NOT KINVIS_BUILD_RENDER)
  return()  # the page test needs `kinvis study generate`, which needs the renderer
endif()
set(browser_dir ${CMAKE_CURRENT_BINARY_DIR}/browser)
foreach(f package.json package-lock.json run_study.mjs)
  configure_file(browser/${f} ${browser_dir}/${f} COPYONLY)
endforeach()
find_program(KINVIS_NPM npm)
find_program(KINVIS_NODE node)
if(NOT KINVIS_NPM OR NOT KINVIS_NODE)
  message(WARNING "node/npm not found: the study browser test will fail (run scripts/install-deps)")
  set(KINVIS_NPM npm)
  set(KINVIS_NODE node)
endif()
add_test(NAME study_browser_npm_ci
  COMMAND ${KINVIS_NPM} ci --no-audit --no-fund --loglevel=error
  WORKING_DIRECTORY ${browser_dir})
set_tests_properties(study_browser_npm_ci PROPERTIES FIXTURES_SETUP study_browser_npm LABELS study TIMEOUT 300)
add_test(NAME study_browser_page
  COMMAND ${KINVIS_NODE} ${browser_dir}/run_study.mjs --kinvis $<TARGET_FILE:kinvis>
          --work ${CMAKE_CURRENT_BINARY_DIR}/browser-run
  WORKING_DIRECTORY ${browser_dir})
set_tests_properties(study_browser_page PROPERTIES FIXTURES_REQUIRED study_browser_npm LABELS study TIMEOUT 300)
