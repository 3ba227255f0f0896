# pybind11 module cuv_native, built against /usr/bin/python3 (set
# Python_EXECUTABLE) so the same .so loads in Debian's Blender.
find_package(Python 3 REQUIRED COMPONENTS Interpreter Development.Module)
find_package(pybind11 CONFIG REQUIRED)
pybind11_add_module(cuv_native module.cpp convert.cpp bind_unwrap.cpp bind_cut.cpp)
target_link_libraries(cuv_native PRIVATE cuv nlohmann_json::nlohmann_json)
set_target_properties(cuv_native PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/python)
# Place a copy in the add-on so it loads straight from the checkout.
add_custom_command(TARGET cuv_native POST_BUILD
  COMMAND ${CMAKE_COMMAND} -E copy $<TARGET_FILE:cuv_native>
          ${PROJECT_SOURCE_DIR}/addon/constrained_uv/$<TARGET_FILE_NAME:cuv_native>)
