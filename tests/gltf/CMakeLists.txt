# glTF conformance (issue 12), ctest label `reference`: real files through
# the real executable.
add_test(NAME gltf.variants_equivalence
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/variants_equivalence.sh $<TARGET_FILE:prism> ${PROJECT_SOURCE_DIR})
set_tests_properties(gltf.variants_equivalence PROPERTIES LABELS reference TIMEOUT 300)
# Every file of the conformance corpus renders, and looks as its probes say
# (tests/data/gltf-conformance/probes.txt: geometry vs background, colour
# classes, brighter-than, same-as; e.g. the sparse-displaced vertex moves).
add_test(NAME gltf.conformance_corpus
         COMMAND python3 ${PROJECT_SOURCE_DIR}/tests/data/gltf-conformance/check_render.py $<TARGET_FILE:prism>)
# COST: one of the longest entries; started early, it does not run alone
# at the end of a parallel ctest.
set_tests_properties(gltf.conformance_corpus PROPERTIES LABELS reference TIMEOUT 300 COST 500)
