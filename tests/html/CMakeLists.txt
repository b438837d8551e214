# The HTML report of `prism compare --html` in headless Chromium (issues 17,
# 28), label `html`. `tools/setup.sh test` installs chromium; without it the
# test fails (a test that cannot run fails, it does not skip).
find_package(Python3 COMPONENTS Interpreter)
if(Python3_FOUND)
  add_test(NAME html.report_in_chromium
           COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/check_report.py $<TARGET_FILE:prism>
                   ${PROJECT_SOURCE_DIR}/scenes)
else()
  add_test(NAME html.report_in_chromium COMMAND ${CMAKE_COMMAND} -E echo "FAIL: python3 is not installed")
  set_tests_properties(html.report_in_chromium PROPERTIES WILL_FAIL TRUE)
endif()
set_tests_properties(html.report_in_chromium PROPERTIES LABELS "html" TIMEOUT 240)
