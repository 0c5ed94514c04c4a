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
  native/test_light_types.cpp
  native/test_uniformity.cpp
  native/test_constraints.cpp
  native/test_dynamic.cpp
  native/test_insertion.cpp
  native/test_optimizers.cpp
  native/test_cleanup.cpp
  native/test_hard_cases.cpp
  native/bsp_builder.cpp
  native/test_bsp_reader.cpp
  native/test_cli_convert.cpp
  native/test_indirect.cpp
  native/test_effects_plan.cpp
  native/test_geometry.cpp
  native/test_free_space.cpp
  native/test_units.cpp
  native/test_level.cpp
  native/test_openarena.cpp
  native/test_mounting.cpp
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
  native/test_capi_geometry.cpp
  native/test_capi_explain.cpp
  native/test_capi_mounting.cpp
  native/test_capi_lights.cpp
  native/test_capi_target_samples.cpp
  native/test_capi_units.cpp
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
  # Every test that starts Debian's Blender starts through launch.py, which
  # drops other Pythons' folders from PATH (Blender would take its Python
  # from them: a pyenv shim of ctest puts one first).
  set(LIGHTOPT_LAUNCH ${LIGHTOPT_SYSTEM_PYTHON} ${PROJECT_SOURCE_DIR}/addon/lightopt/core/launch.py)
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
      # -b has no GPU: the Xvfb window test below draws the preview on 3.4.
      if(test_name STREQUAL "test_preview")
        continue()
      endif()
      add_test(NAME addon_blender_${test_name}
        COMMAND ${LIGHTOPT_LAUNCH} ${LIGHTOPT_BLENDER} -b --factory-startup --python-exit-code 1
                --python ${CMAKE_CURRENT_SOURCE_DIR}/addon/run_pytest.py -- -q ${test_file})
      set_tests_properties(addon_blender_${test_name} PROPERTIES ENVIRONMENT "${LIGHTOPT_ADDON_ENV}")
    endforeach()
    # The interactive path (modal run, Esc, undo) in a real window under Xvfb.
    find_program(LIGHTOPT_XVFB_RUN xvfb-run)
    if(LIGHTOPT_XVFB_RUN)
      add_test(NAME addon_gui_window
        COMMAND ${LIGHTOPT_LAUNCH} ${LIGHTOPT_XVFB_RUN} -a -s "-screen 0 1600x900x24"
                ${LIGHTOPT_BLENDER} --factory-startup --enable-event-simulate
                --python ${CMAKE_CURRENT_SOURCE_DIR}/addon/gui/window_check.py)
      set_tests_properties(addon_gui_window PROPERTIES ENVIRONMENT "${LIGHTOPT_ADDON_ENV}"
                           TIMEOUT 600)
    endif()
  endif()

  # The same files on each bpy wheel of requirements/bpy.txt (Blender as a
  # Python module, in BUILD/venv-bpy-X.Y made by scripts/setup-bpy.sh):
  # addon_bpy45_*, addon_bpy50_*. On the newest, addon_bpy50_extension_* run
  # them again on the extension zip installed through Blender's extension
  # machinery; addon_extension_zip builds and validates that zip first.
  # (test_export_job runs its job through the pipeline's bpy runner there.)
  file(GLOB LIGHTOPT_BPY_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/addon/blender/test_*.py)
  file(STRINGS ${PROJECT_SOURCE_DIR}/requirements/bpy.txt LIGHTOPT_BPY_PINS REGEX "^bpy==")
  set(LIGHTOPT_EXTENSION_ZIP ${CMAKE_BINARY_DIR}/lightopt-extension.zip)
  add_test(NAME addon_extension_zip
    COMMAND ${PROJECT_SOURCE_DIR}/scripts/build-extension.sh ${LIGHTOPT_EXTENSION_ZIP})
  set_tests_properties(addon_extension_zip PROPERTIES FIXTURES_SETUP lightopt_extension
    ENVIRONMENT "LIGHTOPT_LIBRARY=$<TARGET_FILE:lightopt>;LIGHTOPT_BUILD_DIR=${CMAKE_BINARY_DIR}")
  foreach(pin ${LIGHTOPT_BPY_PINS})
    string(REGEX REPLACE "^bpy==([0-9]+)\\.([0-9]+).*" "\\1.\\2" version ${pin})
    string(REPLACE "." "" tag ${version})
    set(LIGHTOPT_BPY_NEWEST ${tag})
    set(venv ${CMAKE_BINARY_DIR}/venv-bpy-${version})
    set(LIGHTOPT_BPY_NEWEST_PYTHON ${venv}/bin/python)
    foreach(test_file ${LIGHTOPT_BPY_TESTS})
      get_filename_component(test_name ${test_file} NAME_WE)
      add_test(NAME addon_bpy${tag}_${test_name}
        COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/addon/run_bpy_pytest.sh ${venv} ${test_file})
      set_tests_properties(addon_bpy${tag}_${test_name} PROPERTIES
        ENVIRONMENT "${LIGHTOPT_ADDON_ENV}" SKIP_RETURN_CODE 77)
    endforeach()
  endforeach()
  foreach(test_file ${LIGHTOPT_BPY_TESTS})
    get_filename_component(test_name ${test_file} NAME_WE)
    set(name addon_bpy${LIGHTOPT_BPY_NEWEST}_extension_${test_name})
    add_test(NAME ${name} COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/addon/run_bpy_pytest.sh ${venv}
                                  ${test_file} ${LIGHTOPT_EXTENSION_ZIP})
    set_tests_properties(${name} PROPERTIES ENVIRONMENT "${LIGHTOPT_ADDON_ENV}"
                         SKIP_RETURN_CODE 77 FIXTURES_REQUIRED lightopt_extension)
  endforeach()

  # The batch pipeline: its Blender- and Dask-free logic with Debian's pytest;
  # then one ctest per scenario on a real local Dask cluster (glTF jobs through
  # the CLI, .blend jobs through Blender and, in test_bpy_runner, through the
  # newest bpy wheel), in the venv that scripts/install-pipeline.sh makes:
  # without it (or the bpy venv) they fail (not run).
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
      set_tests_properties(${test_name} PROPERTIES
                           ENVIRONMENT "${LIGHTOPT_ADDON_ENV};LIGHTOPT_BPY_PYTHON=${LIGHTOPT_BPY_NEWEST_PYTHON}"
                           RESOURCE_LOCK dask_cluster TIMEOUT 600)
    endforeach()
  endif()

  # The benchmark study's scene script (real headless Blender) and its results
  # file handling, with pytest from Debian's python.
  add_test(NAME study_tests
    COMMAND ${LIGHTOPT_LAUNCH} /usr/bin/python3 -m pytest -q -p no:cacheprovider
            ${CMAKE_CURRENT_SOURCE_DIR}/study)
  set_tests_properties(study_tests PROPERTIES ENVIRONMENT "LIGHTOPT_LIBRARY=$<TARGET_FILE:lightopt>")
endif()
