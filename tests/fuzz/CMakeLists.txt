# libFuzzer targets (LIGHTOPT_FUZZ=ON, clang only; the top-level CMakeLists
# instruments every target with -fsanitize=fuzzer-no-link and the sanitizers)
# and their seed corpora, written at build time from small valid scenes.
set(LIGHTOPT_FUZZ_TARGETS gltf scene_create)
foreach(target IN LISTS LIGHTOPT_FUZZ_TARGETS)
  add_executable(fuzz_${target} fuzz_${target}.cpp)
  target_link_options(fuzz_${target} PRIVATE -fsanitize=fuzzer)
endforeach()
target_link_libraries(fuzz_gltf PRIVATE lightopt_core)
# Through the C ABI, as a client: lightopt.h only.
target_link_libraries(fuzz_scene_create PRIVATE lightopt)

add_executable(make_fuzz_seeds make_seeds.cpp)
target_link_libraries(make_fuzz_seeds PRIVATE lightopt_core)
set(seeds ${CMAKE_CURRENT_BINARY_DIR}/seeds)
add_custom_command(OUTPUT ${seeds}/stamp
  COMMAND make_fuzz_seeds ${seeds}
  COMMAND ${CMAKE_COMMAND} -E touch ${seeds}/stamp
  DEPENDS make_fuzz_seeds
  COMMENT "Writing the fuzz seed corpora")
add_custom_target(fuzz_seeds ALL DEPENDS ${seeds}/stamp)
