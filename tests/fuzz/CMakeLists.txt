# libFuzzer targets (LIGHTOPT_FUZZ=ON, clang only; the top-level CMakeLists
# instruments every target with -fsanitize=fuzzer-no-link and the sanitizers)
# and their seed corpora, written at build time from small valid scenes.

# The readers: one source, built per reader (see fuzz_reader.cpp).
foreach(reader gltf bsp)
  add_executable(fuzz_${reader} fuzz_reader.cpp)
  target_link_libraries(fuzz_${reader} PRIVATE lightopt_core)
  target_link_options(fuzz_${reader} PRIVATE -fsanitize=fuzzer)
endforeach()
target_compile_definitions(fuzz_gltf PRIVATE LIGHTOPT_FUZZ_READER=readGltfBytes LIGHTOPT_FUZZ_HEADER="io/gltf.h")
target_compile_definitions(fuzz_bsp PRIVATE LIGHTOPT_FUZZ_READER=readBspBytes LIGHTOPT_FUZZ_HEADER="io/bsp.h")

# Scene creation through the C ABI, as a client: lightopt.h only.
add_executable(fuzz_scene_create fuzz_scene_create.cpp)
target_link_libraries(fuzz_scene_create PRIVATE lightopt)
target_link_options(fuzz_scene_create PRIVATE -fsanitize=fuzzer)

# The BSP seeds come from the tests' own BSP builder.
add_executable(make_fuzz_seeds make_seeds.cpp ../native/bsp_builder.cpp)
target_link_libraries(make_fuzz_seeds PRIVATE lightopt_core)
target_include_directories(make_fuzz_seeds PRIVATE ../native)
set(seeds ${CMAKE_CURRENT_BINARY_DIR}/seeds)
add_custom_command(OUTPUT ${seeds}/stamp
  COMMAND make_fuzz_seeds ${seeds}
  COMMAND ${CMAKE_COMMAND} -E touch ${seeds}/stamp
  DEPENDS make_fuzz_seeds
  COMMENT "Writing the fuzz seed corpora")
add_custom_target(fuzz_seeds ALL DEPENDS ${seeds}/stamp)
