# The nanobind extension fhdrl._core and the files the Python package ships (maps, weights,
# configs), installed as the "python" component: scikit-build-core installs only that component
# into the wheel, so the C++ headers, static libraries and CMake package stay out of it.
find_package(Python 3.9 REQUIRED COMPONENTS Interpreter Development.Module)
execute_process(COMMAND "${Python_EXECUTABLE}" -m nanobind --cmake_dir
                OUTPUT_STRIP_TRAILING_WHITESPACE OUTPUT_VARIABLE nanobind_ROOT)
find_package(nanobind CONFIG REQUIRED)

file(GLOB binding_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
nanobind_add_module(_core NB_STATIC ${binding_sources})
target_link_libraries(_core PRIVATE fhdrl::benchmark fhdrl::learning fhdrl::exploration fhdrl_warnings)
target_include_directories(_core PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)

nanobind_add_stub(_core_stub MODULE _core OUTPUT _core.pyi PYTHON_PATH $<TARGET_FILE_DIR:_core> DEPENDS _core)

install(TARGETS _core LIBRARY DESTINATION fhdrl COMPONENT python)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/_core.pyi DESTINATION fhdrl COMPONENT python)
install(DIRECTORY ${PROJECT_SOURCE_DIR}/data/maps DESTINATION fhdrl/data COMPONENT python)
install(DIRECTORY ${PROJECT_SOURCE_DIR}/weights/ DESTINATION fhdrl/weights COMPONENT python)
install(DIRECTORY ${PROJECT_SOURCE_DIR}/configs/ DESTINATION fhdrl/configs COMPONENT python)
