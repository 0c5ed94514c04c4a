find_package(embree 3 REQUIRED)
find_package(TBB REQUIRED)
find_package(glm REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 REQUIRED)

# Everything but the C ABI, as a static library: the shared library and the
# native tests are made from it.
add_library(lightopt_core STATIC
  src/error.cpp
  src/light.cpp
  src/geometry.cpp
  src/scene.cpp
  src/target_samples.cpp
  src/scene_validation.cpp
  src/ray_tracer.cpp
  src/settings.cpp
  src/setting_units.cpp
  src/settings_json.cpp
  src/task_presets.cpp
  src/free_space.cpp
  src/constraints.cpp
  src/lamp_limits.cpp
  src/mounting.cpp
  src/effects.cpp
  src/objective.cpp
  src/uniformity.cpp
  src/radiance/direct.cpp
  src/radiance/direct_lanes.cpp
  src/radiance/lights/area.cpp
  src/radiance/lights/emitter.cpp
  src/radiance/lights/ies.cpp
  src/radiance/lights/projected_solid_angle.cpp
  src/radiance/lights/spot.cpp
  src/radiance/convex_interior.cpp
  src/radiance/transport.cpp
  src/radiance/transport_cache.cpp
  src/radiance/vertex_lanes.cpp
  src/radiance/indirect.cpp
  src/radiance/source_average.cpp
  src/optim/parameter_space.cpp
  src/optim/adam.cpp
  src/optim/lbfgs.cpp
  src/dynamic/run_context.cpp
  src/dynamic/candidates.cpp
  src/dynamic/light_types.cpp
  src/dynamic/insertion.cpp
  src/dynamic/phases.cpp
  src/dynamic/merge.cpp
  src/dynamic/removal.cpp
  src/dynamic/level.cpp
  src/dynamic/loop.cpp
  src/dynamic/explanation.cpp
  src/light_grid.cpp
  src/io/report.cpp
  src/io/atomic_file.cpp
  src/io/bsp.cpp
  src/io/confined_files.cpp
  src/io/input_file.cpp
  src/io/json_nesting.cpp
  src/io/gltf_reader.cpp
  src/io/gltf_writer.cpp
  src/io/scene_file.cpp
  src/io/tinygltf_implementation.cpp
)
target_include_directories(lightopt_core PUBLIC include src)
target_compile_definitions(lightopt_core PUBLIC
  LIGHTOPT_VERSION="${PROJECT_VERSION}"
  GLM_FORCE_XYZW_ONLY
  TINYGLTF_NO_STB_IMAGE TINYGLTF_NO_STB_IMAGE_WRITE TINYGLTF_NO_EXTERNAL_IMAGE)
target_compile_options(lightopt_core PRIVATE -Wall -Wextra -fvisibility=hidden)
# The lane loops' square roots become SIMD instructions only when they need
# not set errno (which nothing reads).
set_source_files_properties(src/radiance/direct_lanes.cpp PROPERTIES COMPILE_OPTIONS -fno-math-errno)
target_link_libraries(lightopt_core PUBLIC embree TBB::tbb glm::glm Eigen3::Eigen nlohmann_json::nlohmann_json)

# The shared library: only the lo_* functions of lightopt.h are exported.
add_library(lightopt SHARED
  src/capi/capi_library.cpp
  src/capi/capi_lights.cpp
  src/capi/capi_geometry.cpp
  src/capi/capi_scene.cpp
  src/capi/capi_run.cpp
)
target_link_libraries(lightopt PRIVATE lightopt_core)
target_include_directories(lightopt PUBLIC include)
target_compile_options(lightopt PRIVATE -Wall -Wextra -fvisibility=hidden)
set_target_properties(lightopt PROPERTIES
  CXX_VISIBILITY_PRESET hidden
  VISIBILITY_INLINES_HIDDEN ON
  LINK_FLAGS "-Wl,--exclude-libs,ALL")

# The command-line tool: a client of the C ABI, like the add-on.
add_executable(lightopt_cli cli/main.cpp cli/commands.cpp cli/convert.cpp cli/evaluate.cpp
  cli/optimize.cpp src/io/atomic_file.cpp src/error.cpp)
target_include_directories(lightopt_cli PRIVATE src)
set_target_properties(lightopt_cli PROPERTIES OUTPUT_NAME lightopt)
target_link_libraries(lightopt_cli PRIVATE lightopt CLI11::CLI11 nlohmann_json::nlohmann_json)
target_compile_options(lightopt_cli PRIVATE -Wall -Wextra)

