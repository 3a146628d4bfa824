cmake_minimum_required(VERSION 3.25)
project(fhdrl VERSION 0.1.0 DESCRIPTION "Frontier-heuristic + TD3 exploration for 2D robots" LANGUAGES CXX)

option(FHDRL_BUILD_TESTS "Build the GoogleTest suites" ON)
option(FHDRL_BUILD_APPS "Build the command-line apps" ON)
option(FHDRL_BUILD_BENCHMARKS "Build fhdrl_microbench (Google Benchmark)" OFF)
option(FHDRL_SANITIZE "Build everything with AddressSanitizer + UndefinedBehaviorSanitizer" OFF)
option(FHDRL_BUILD_FUZZERS "Build the libFuzzer targets of fuzz/ (clang only), everything with ASan + UBSan + coverage for libFuzzer" OFF)
option(FHDRL_BUILD_PYTHON "Build the nanobind extension of the Python package (python/; pip sets this)" OFF)
option(FHDRL_LEARNER_SIMD "Batched Mlp products (training) on an AVX-512 or AVX2+FMA GEMM where the CPU has it (checked at run time); the single-sample forward (inference) is never affected" ON)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

if(FHDRL_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

if(FHDRL_BUILD_FUZZERS)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "FHDRL_BUILD_FUZZERS needs clang (configure with CXX=clang++): libFuzzer comes with clang")
  endif()
  # The library is instrumented for libFuzzer's coverage (fuzzer-no-link); only the fuzz targets link its main.
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

include(GNUInstallDirs)
include(cmake/FhdrlModule.cmake)

# ---- dependencies (all Debian packages) ----
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(OpenCV REQUIRED COMPONENTS core imgcodecs imgproc videoio)
find_package(box2d 2.4 REQUIRED)
find_package(octomap REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json 3 REQUIRED)

# ---- modules, lowest level first; a module links only downward (docs/design/architecture.md) ----
fhdrl_add_module(core        PUBLIC Eigen3::Eigen)
fhdrl_add_module(io          PUBLIC fhdrl::core PRIVATE yaml-cpp opencv_core opencv_imgcodecs nlohmann_json::nlohmann_json)
fhdrl_add_module(frontier    PUBLIC fhdrl::core)
fhdrl_add_module(scoring     PUBLIC fhdrl::core fhdrl::frontier)
fhdrl_add_module(mapping     PUBLIC fhdrl::core PRIVATE octomap octomath)
fhdrl_add_module(sim         PUBLIC fhdrl::core PRIVATE box2d::box2d)
fhdrl_add_module(nn          PUBLIC fhdrl::core fhdrl::io PRIVATE nlohmann_json::nlohmann_json)
fhdrl_add_module(planning    PUBLIC fhdrl::core)
fhdrl_add_module(control     PUBLIC fhdrl::core fhdrl::nn fhdrl::planning)
fhdrl_add_module(viz         PUBLIC fhdrl::core fhdrl::frontier opencv_core PRIVATE fhdrl::io opencv_imgproc opencv_imgcodecs opencv_videoio)
fhdrl_add_module(exploration PUBLIC fhdrl::core fhdrl::io fhdrl::frontier fhdrl::scoring fhdrl::mapping
                                    fhdrl::sim fhdrl::nn fhdrl::planning fhdrl::control
                             PRIVATE nlohmann_json::nlohmann_json yaml-cpp)
fhdrl_add_module(learning    PUBLIC fhdrl::core fhdrl::io fhdrl::nn fhdrl::sim fhdrl::control
                             PRIVATE nlohmann_json::nlohmann_json yaml-cpp)
fhdrl_add_module(benchmark   PUBLIC fhdrl::exploration fhdrl::io fhdrl::viz
                             PRIVATE nlohmann_json::nlohmann_json)

# The only files compiled beyond the default target (each renames Eigen, see their header
# comments); everything else, inference included, rounds exactly as before.
if(FHDRL_LEARNER_SIMD)
  include(CheckCXXCompilerFlag)
  check_cxx_compiler_flag("-mavx2 -mfma" FHDRL_COMPILER_TAKES_AVX2)
  check_cxx_compiler_flag("-mavx512f -mfma" FHDRL_COMPILER_TAKES_AVX512)
  if(FHDRL_COMPILER_TAKES_AVX2)
    set_source_files_properties(${PROJECT_SOURCE_DIR}/src/nn/sgemm_avx2.cpp PROPERTIES COMPILE_OPTIONS "-mavx2;-mfma")
    target_compile_definitions(fhdrl_nn PRIVATE FHDRL_HAVE_AVX2_KERNEL)
  endif()
  if(FHDRL_COMPILER_TAKES_AVX512)
    set_source_files_properties(${PROJECT_SOURCE_DIR}/src/nn/sgemm_avx512.cpp PROPERTIES COMPILE_OPTIONS
                                "-mavx512f;-mfma;-Wno-uninitialized;-Wno-maybe-uninitialized")  # avx512fintrin.h self-initialises on purpose
    target_compile_definitions(fhdrl_nn PRIVATE FHDRL_HAVE_AVX512_KERNEL)
  endif()
  if(NOT FHDRL_COMPILER_TAKES_AVX2 AND NOT FHDRL_COMPILER_TAKES_AVX512)
    message(STATUS "fhdrl: the compiler takes neither -mavx2 nor -mavx512f; training uses the portable GEMM")
  endif()
endif()

add_library(fhdrl INTERFACE)
add_library(fhdrl::fhdrl ALIAS fhdrl)
target_link_libraries(fhdrl INTERFACE ${FHDRL_MODULES})
install(TARGETS fhdrl EXPORT fhdrlTargets)

if(FHDRL_BUILD_APPS)
  find_package(CLI11 REQUIRED)
  # apps/app_common: what every app shares (option helpers, the shipped-file lookup, the exit-code rule).
  add_library(fhdrl_app_common STATIC apps/app_common.cpp)
  target_include_directories(fhdrl_app_common PUBLIC ${PROJECT_SOURCE_DIR}/apps)
  target_link_libraries(fhdrl_app_common PUBLIC fhdrl::core CLI11::CLI11 PRIVATE fhdrl_warnings)
  target_compile_definitions(fhdrl_app_common PRIVATE FHDRL_DATA_DIR="${PROJECT_SOURCE_DIR}/data"
                                                      FHDRL_INSTALLED_DATA_DIR="${CMAKE_INSTALL_FULL_DATADIR}/fhdrl")
  # Each app links the one product it wires up.
  set(FHDRL_APP_LIBS_fhdrl_explore fhdrl::exploration fhdrl::viz)
  set(FHDRL_APP_LIBS_fhdrl_frontiers fhdrl::io fhdrl::frontier fhdrl::scoring fhdrl::planning fhdrl::viz)
  set(FHDRL_APP_LIBS_fhdrl_bench fhdrl::benchmark)
  set(FHDRL_APP_LIBS_fhdrl_train fhdrl::learning)
  set(FHDRL_APP_LIBS_fhdrl_reference fhdrl::benchmark)
  set(FHDRL_APPS "")
  foreach(app fhdrl_explore fhdrl_frontiers fhdrl_bench fhdrl_train fhdrl_reference)
    add_executable(${app} apps/${app}.cpp)
    target_link_libraries(${app} PRIVATE ${FHDRL_APP_LIBS_${app}} fhdrl_app_common nlohmann_json::nlohmann_json fhdrl_warnings)
    install(TARGETS ${app} RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
    list(APPEND FHDRL_APPS ${app})
  endforeach()
endif()

if(FHDRL_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()

if(FHDRL_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()

if(FHDRL_BUILD_FUZZERS)
  add_subdirectory(fuzz)
endif()

if(FHDRL_BUILD_PYTHON)
  add_subdirectory(python)
endif()

# ---- install + package config so that find_package(fhdrl) works ----
include(CMakePackageConfigHelpers)
install(DIRECTORY include/fhdrl DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(DIRECTORY data/ DESTINATION ${CMAKE_INSTALL_DATADIR}/fhdrl OPTIONAL)
install(DIRECTORY weights/ DESTINATION ${CMAKE_INSTALL_DATADIR}/fhdrl/weights OPTIONAL)
install(DIRECTORY configs/ DESTINATION ${CMAKE_INSTALL_DATADIR}/fhdrl/configs OPTIONAL)
install(EXPORT fhdrlTargets NAMESPACE fhdrl:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/fhdrl)
configure_package_config_file(cmake/fhdrlConfig.cmake.in ${PROJECT_BINARY_DIR}/fhdrlConfig.cmake
                              INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/fhdrl)
write_basic_package_version_file(${PROJECT_BINARY_DIR}/fhdrlConfigVersion.cmake COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/fhdrlConfig.cmake ${PROJECT_BINARY_DIR}/fhdrlConfigVersion.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/fhdrl)
