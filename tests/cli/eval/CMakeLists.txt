# eval / fit / cube-info through the real executable (issues 29 and 35;
# tests/README.md): label cli.
foreach(case heldout_summary seeded_summary illuminant_names fit_aliases cube_info_seeded cross_validate)
  add_test(NAME cli.eval.${case}
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cases.sh ${case} $<TARGET_FILE:prism> ${PROJECT_SOURCE_DIR}
                   ${CMAKE_CURRENT_BINARY_DIR}/${case})
  # Generous: the cross-validation case fits 6 small cubes (~10 s CPU),
  # and the shared machine runs at load 20 at times.
  set_tests_properties(cli.eval.${case} PROPERTIES LABELS cli TIMEOUT 300)
endforeach()
add_test(NAME cli.eval.plot_cubes
         COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/check_plot.py $<TARGET_FILE:prism>
                 ${PROJECT_SOURCE_DIR}/uplift/data/reflectances/colorchecker_n_ohta.csv ${CMAKE_CURRENT_BINARY_DIR})
set_tests_properties(cli.eval.plot_cubes PROPERTIES LABELS cli TIMEOUT 120)
