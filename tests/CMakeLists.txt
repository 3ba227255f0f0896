# C++ tests (GoogleTest, run by ctest). The Blender tests are run by
# scripts/test.sh through Blender's own Python.
find_package(GTest REQUIRED)
file(GLOB CUV_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cpp/*.cpp)
add_executable(cuv_tests ${CUV_TEST_SOURCES})
target_link_libraries(cuv_tests PRIVATE cuv GTest::gtest_main nlohmann_json::nlohmann_json)
target_compile_definitions(cuv_tests PRIVATE
  CUV_CLI_PATH="$<TARGET_FILE:cuv_cli>"
  CUV_CATALOGUE_DIR="${CMAKE_CURRENT_SOURCE_DIR}/bad_input"
  CUV_TEST_TMPDIR="${CMAKE_CURRENT_BINARY_DIR}/tmp")
add_dependencies(cuv_tests cuv_cli)
include(GoogleTest)
gtest_discover_tests(cuv_tests DISCOVERY_TIMEOUT 60)
