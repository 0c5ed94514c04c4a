find_package(GTest REQUIRED)
include(GoogleTest)

# Procedural rooms for the tests and the benchmarks.
add_library(lightopt_test_scenes STATIC native/mesh_builder.cpp)
target_link_libraries(lightopt_test_scenes PUBLIC lightopt_core)
target_include_directories(lightopt_test_scenes PUBLIC native)

# Tests of the library's insides, linked against the static core.
add_executable(native_tests
  native/finite_differences.cpp
  native/test_direct_radiance.cpp
  native/test_objective.cpp
  native/test_gradients.cpp
  native/test_constraints.cpp
  native/test_dynamic.cpp
  native/test_optimizers.cpp
  native/test_cleanup.cpp
  native/test_hard_cases.cpp
  native/bsp_builder.cpp
  native/test_bsp_reader.cpp
  native/test_cli_convert.cpp
  native/test_indirect.cpp
  native/test_effects_plan.cpp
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
  native/test_capi_plan.cpp
  native/test_capi_bad_input.cpp
)
target_link_libraries(capi_tests PRIVATE lightopt lightopt_test_scenes GTest::gtest_main)
gtest_discover_tests(capi_tests DISCOVERY_TIMEOUT 60)

# The command-line tool, with pytest from Debian's python.
add_test(NAME cli_tests
  COMMAND /usr/bin/python3 -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/cli)
set_tests_properties(cli_tests PROPERTIES ENVIRONMENT "LIGHTOPT_CLI=$<TARGET_FILE:lightopt_cli>")

# Python and Blender load liblightopt.so into a process that was not built
# with the sanitizers, whose runtime must come first: a sanitizer build tests
# the library through the native, C ABI and command-line tests only.
if(NOT LIGHTOPT_SANITIZE)
  # The Blender add-on. Its Blender-independent part runs in the system
  # python (/usr/bin/python3, which has numpy and pytest; the python3 first on
  # PATH may not), the rest inside headless Blender. Both load the
  # liblightopt.so built here.
  find_program(LIGHTOPT_SYSTEM_PYTHON python3 PATHS /usr/bin NO_DEFAULT_PATH)
  find_program(LIGHTOPT_BLENDER blender)
  enable_language(C)
  # The struct layouts a C compiler makes of lightopt.h, for the ctypes mirror.
  add_executable(abi_layout addon/abi_layout.c)
  target_link_libraries(abi_layout PRIVATE lightopt)
  set(LIGHTOPT_ADDON_ENV
    "LIGHTOPT_LIBRARY=$<TARGET_FILE:lightopt>"
    "LIGHTOPT_ABI_LAYOUT=$<TARGET_FILE:abi_layout>"
    "LIGHTOPT_CLI=$<TARGET_FILE:lightopt_cli>")
  if(LIGHTOPT_SYSTEM_PYTHON)
    add_test(NAME addon_pure
      COMMAND ${LIGHTOPT_SYSTEM_PYTHON} -m pytest -q -p no:cacheprovider
              ${CMAKE_CURRENT_SOURCE_DIR}/addon/pure)
    set_tests_properties(addon_pure PROPERTIES ENVIRONMENT "${LIGHTOPT_ADDON_ENV}")
  endif()
  if(LIGHTOPT_BLENDER)
    # One ctest per file, so ctest -j2 runs two Blenders side by side.
    file(GLOB LIGHTOPT_BLENDER_TESTS CONFIGURE_DEPENDS
         ${CMAKE_CURRENT_SOURCE_DIR}/addon/blender/test_*.py)
    foreach(test_file ${LIGHTOPT_BLENDER_TESTS})
      get_filename_component(test_name ${test_file} NAME_WE)
      add_test(NAME addon_blender_${test_name}
        COMMAND ${LIGHTOPT_BLENDER} -b --factory-startup --python-exit-code 1
                --python ${CMAKE_CURRENT_SOURCE_DIR}/addon/run_pytest.py -- -q ${test_file})
      set_tests_properties(addon_blender_${test_name} PROPERTIES ENVIRONMENT "${LIGHTOPT_ADDON_ENV}")
    endforeach()
    # The interactive path (modal run, Esc, undo) in a real window under Xvfb.
    find_program(LIGHTOPT_XVFB_RUN xvfb-run)
    if(LIGHTOPT_XVFB_RUN)
      add_test(NAME addon_gui_window
        COMMAND ${LIGHTOPT_XVFB_RUN} -a -s "-screen 0 1600x900x24"
                ${LIGHTOPT_BLENDER} --factory-startup --enable-event-simulate
                --python ${CMAKE_CURRENT_SOURCE_DIR}/addon/gui/window_check.py)
      set_tests_properties(addon_gui_window PROPERTIES ENVIRONMENT "${LIGHTOPT_ADDON_ENV}"
                           TIMEOUT 600)
    endif()
  endif()

  # The batch pipeline: its Blender- and Dask-free logic with Debian's pytest;
  # then one ctest per scenario on a real local Dask cluster (glTF jobs through
  # the CLI, .blend jobs through Blender), in the venv that
  # scripts/install-pipeline.sh makes: without it they fail (not run).
  add_test(NAME pipeline_pure
    COMMAND /usr/bin/python3 -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/pipeline/pure)
  if(LIGHTOPT_BLENDER)
    file(GLOB LIGHTOPT_PIPELINE_TESTS CONFIGURE_DEPENDS
         ${CMAKE_CURRENT_SOURCE_DIR}/pipeline/cluster/test_*.py)
    foreach(test_file ${LIGHTOPT_PIPELINE_TESTS})
      get_filename_component(test_name ${test_file} NAME_WE)
      string(REGEX REPLACE "^test_" "pipeline_" test_name ${test_name})
      add_test(NAME ${test_name}
        COMMAND ${CMAKE_BINARY_DIR}/venv-pipeline/bin/python -m pytest -q -p no:cacheprovider ${test_file})
      # One cluster at a time: each starts two worker processes on 2 cores.
      set_tests_properties(${test_name} PROPERTIES ENVIRONMENT "${LIGHTOPT_ADDON_ENV}"
                           RESOURCE_LOCK dask_cluster TIMEOUT 600)
    endforeach()
  endif()

  # The benchmark study's scene script (real headless Blender) and its results
  # file handling, with pytest from Debian's python.
  add_test(NAME study_tests
    COMMAND /usr/bin/python3 -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/study)
  set_tests_properties(study_tests PROPERTIES ENVIRONMENT "LIGHTOPT_LIBRARY=$<TARGET_FILE:lightopt>")
endif()
