# uplift: colour science, spectra, sigmoid and moment models, cubes, fitting.
# Never depends on renderer/; uses common/ (the error type, the hot-section macro, the progress bar).
file(GLOB_RECURSE PRISM_DATA_FILES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/data/*.csv)
set(PRISM_EMBEDDED_CPP ${CMAKE_CURRENT_BINARY_DIR}/builtin_data_files.cpp)
set(PRISM_EMBEDDED_LIST ${CMAKE_CURRENT_BINARY_DIR}/builtin_data_files.txt)
file(WRITE ${PRISM_EMBEDDED_LIST} "${PRISM_DATA_FILES}")
add_custom_command(
  OUTPUT ${PRISM_EMBEDDED_CPP}
  COMMAND ${CMAKE_COMMAND} -DOUTPUT=${PRISM_EMBEDDED_CPP}
          -DBASE=${CMAKE_CURRENT_SOURCE_DIR}/data -DLIST_FILE=${PRISM_EMBEDDED_LIST}
          -P ${PROJECT_SOURCE_DIR}/cmake/embed_text.cmake
  DEPENDS ${PRISM_DATA_FILES} ${PROJECT_SOURCE_DIR}/cmake/embed_text.cmake
  COMMENT "Embedding the built-in spectra")

file(GLOB PRISM_UPLIFT_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(prism_uplift STATIC ${PRISM_UPLIFT_SOURCES} ${PRISM_EMBEDDED_CPP})
target_include_directories(prism_uplift PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(prism_uplift PUBLIC prism_common TBB::tbb PRIVATE Ceres::ceres Eigen3::Eigen PkgConfig::XXHASH)
