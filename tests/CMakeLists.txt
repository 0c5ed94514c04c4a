find_package(GTest REQUIRED)
include(GoogleTest)

# Procedural rooms for the tests and the benchmarks.
add_library(lightopt_test_scenes STATIC native/mesh_builder.cpp)
target_link_libraries(lightopt_test_scenes PUBLIC lightopt_core)
target_include_directories(lightopt_test_scenes PUBLIC native)

# Tests of the library's insides, linked against the static core.
add_executable(native_tests
  native/test_direct_radiance.cpp
  native/test_objective.cpp
  native/test_gradients.cpp
  native/test_constraints.cpp
  native/test_dynamic.cpp
  native/test_optimizers.cpp
  native/test_cleanup.cpp
  native/bsp_builder.cpp
  native/test_bsp_reader.cpp
  native/test_cli_convert.cpp
)
target_link_libraries(native_tests PRIVATE lightopt_test_scenes GTest::gtest_main)
# test_cli_convert.cpp runs the real command-line tool.
add_dependencies(native_tests lightopt_cli)
target_compile_definitions(native_tests PRIVATE LIGHTOPT_CLI="$<TARGET_FILE:lightopt_cli>")
gtest_discover_tests(native_tests DISCOVERY_TIMEOUT 60)

# Tests of the C ABI, linked against liblightopt.so as any client would be.
# (The procedural meshes come from the core; every lo_* call goes to the .so.)
add_executable(capi_tests
  native/test_capi_validation.cpp
  native/test_capi_run.cpp
)
target_link_libraries(capi_tests PRIVATE lightopt lightopt_test_scenes GTest::gtest_main)
gtest_discover_tests(capi_tests DISCOVERY_TIMEOUT 60)

# The command-line tool, with pytest from Debian's python.
add_test(NAME cli_tests
  COMMAND /usr/bin/python3 -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/cli)
set_tests_properties(cli_tests PROPERTIES ENVIRONMENT "LIGHTOPT_CLI=$<TARGET_FILE:lightopt_cli>")

# The benchmark study's scene script (real headless Blender) and its results
# file handling, with pytest from Debian's python.
add_test(NAME study_tests
  COMMAND /usr/bin/python3 -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/study)
set_tests_properties(study_tests PROPERTIES ENVIRONMENT "LIGHTOPT_LIBRARY=$<TARGET_FILE:lightopt>")
