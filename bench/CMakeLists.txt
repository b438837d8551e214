# Benchmark programs: they print tables and are not tests (bench/README.md).
# Added after tools/, whose built-in cubes some of them embed.

# The colour library.
add_executable(bench_moments bench_moments.cpp)
target_link_libraries(bench_moments PRIVATE prism_uplift)
add_executable(bench_moment_fit bench_moment_fit.cpp)
target_link_libraries(bench_moment_fit PRIVATE prism_uplift)
add_executable(bench_constraint_moments bench_constraint_moments.cpp)
target_link_libraries(bench_constraint_moments PRIVATE prism_uplift)
add_executable(bench_cubes bench_cubes.cpp)
target_link_libraries(bench_cubes PRIVATE prism_builtin_cubes prism_uplift)

# The renderer.
# prism vs plain Embree rays/s on DamagedHelmet.
add_executable(bench_render bench_render.cpp)
target_link_libraries(bench_render PRIVATE prism_builtin_cubes prism_renderer prism_uplift embree TBB::tbb)
target_compile_definitions(bench_render PRIVATE
  PRISM_DEFAULT_BENCH_SCENE="${PROJECT_SOURCE_DIR}/tests/data/models/DamagedHelmet/DamagedHelmet.gltf")
# Rays/s, noise and the dispersion cost on a glass-heavy scene.
add_executable(bench_glass bench_glass.cpp)
target_link_libraries(bench_glass PRIVATE prism_builtin_cubes prism_renderer prism_uplift TBB::tbb)
# Equal-time relative RMSE of bdpt against path on a glass-ball caustic.
add_executable(bench_bdpt_caustic bench_bdpt_caustic.cpp)
target_link_libraries(bench_bdpt_caustic PRIVATE prism_builtin_cubes prism_renderer prism_uplift TBB::tbb)
# Mean CIEDE2000 of two EXRs over 4x4 blocks (the Cycles peers in bench/blender/).
add_executable(bench_compare_alpha compare_alpha.cpp)
target_link_libraries(bench_compare_alpha PRIVATE OpenEXR::OpenEXR Imath::Imath)
add_executable(bench_compare_exr compare_exr.cpp)
target_link_libraries(bench_compare_exr PRIVATE prism_renderer prism_uplift)
# The C++ lookup's throughput against the Python module's Cube.query
# (bench/bench_python.py).
add_executable(bench_query bench_query.cpp)
target_link_libraries(bench_query PRIVATE prism_builtin_cubes prism_uplift TBB::tbb)
# Relative RMSE of an EXR against a reference (bench_convergence.sh).
add_executable(bench_relative_rmse relative_rmse.cpp)
target_link_libraries(bench_relative_rmse PRIVATE prism_renderer prism_uplift)
