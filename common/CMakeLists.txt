# common: what every layer shares and that belongs to none of them: the one
# error type (prism::Error), the hot-text section macro and the progress bar.
add_library(prism_common STATIC progress.cpp)
target_include_directories(prism_common PUBLIC ${PROJECT_SOURCE_DIR})
