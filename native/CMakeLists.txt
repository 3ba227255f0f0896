# The library `cuv` and the CLI `bin/cuv`.
file(GLOB_RECURSE CUV_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(cuv STATIC ${CUV_SOURCES})
add_library(cuv::cuv ALIAS cuv)
target_include_directories(cuv PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(cuv
  PUBLIC Eigen3::Eigen OpenMeshCore
  PRIVATE SuiteSparse::SPQR SuiteSparse::CHOLMOD METIS::METIS nlohmann_json::nlohmann_json Threads::Threads)
# OpenMesh's headers use M_PI and friends.
target_compile_definitions(cuv PUBLIC _USE_MATH_DEFINES)
target_compile_options(cuv PRIVATE -Wall -Wextra)

add_executable(cuv_cli cli/main.cpp)
set_target_properties(cuv_cli PROPERTIES OUTPUT_NAME cuv)
target_link_libraries(cuv_cli PRIVATE cuv nlohmann_json::nlohmann_json)
