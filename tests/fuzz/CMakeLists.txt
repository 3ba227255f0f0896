# libFuzzer harnesses (CUV_BUILD_FUZZ=ON, clang only). The top-level
# CMakeLists.txt builds the whole library with ASan + UBSan in that mode;
# tests/fuzz/run.sh configures such a build tree and runs every harness.
foreach(harness fuzz_unwrap fuzz_files)
  add_executable(${harness} ${harness}.cpp)
  target_link_libraries(${harness} PRIVATE cuv nlohmann_json::nlohmann_json)
  target_compile_options(${harness} PRIVATE -fsanitize=fuzzer)
  target_link_options(${harness} PRIVATE -fsanitize=fuzzer)
endforeach()
