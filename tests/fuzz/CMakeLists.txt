# libFuzzer targets (MORPHKIT_FUZZ=ON, clang++; tools/fuzz.sh builds and runs them, docs/testing.md).
# The library is compiled with -fsanitize=fuzzer-no-link plus ASan/UBSan (top-level CMakeLists.txt);
# each target links libFuzzer's main.
foreach(name obj mtl timeline gltf capture rig)
  add_executable(fuzz_${name} fuzz_${name}.cpp)
  target_link_libraries(fuzz_${name} PRIVATE morphkit_internal)
  target_compile_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
  target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
  morphkit_warnings(fuzz_${name})
endforeach()
# The glTF target includes tinygltf's header (gltf/gltf_model.hpp), like the library's own readers.
target_link_libraries(fuzz_gltf PRIVATE nlohmann_json::nlohmann_json)
target_include_directories(fuzz_gltf PRIVATE /usr/include/stb)
