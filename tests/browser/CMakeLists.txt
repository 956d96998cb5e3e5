# The reports in headless Chromium (issue 15): marks counted, a jam hovered and clicked,
# no console message, nothing loaded from outside the page; screenshots in the build tree.
add_test(NAME browser_reports
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/report_in_browser.sh $<TARGET_FILE:jamscope>
          ${PROJECT_SOURCE_DIR}/notebooks_data/smoke-rough-400um/run.h5 ${CMAKE_CURRENT_BINARY_DIR}/reports)
set_tests_properties(browser_reports PROPERTIES PASS_REGULAR_EXPRESSION "PASS: the reports work in a browser"
  SKIP_RETURN_CODE 77 TIMEOUT 300)
