find_package(GTest REQUIRED)
include(GoogleTest)

# Extra libraries a suite needs beyond its own module (e.g. maps loaded from io).
set(FHDRL_TEST_EXTRA_LIBS_frontier "")
set(FHDRL_TEST_EXTRA_LIBS_scoring fhdrl::io fhdrl::planning)
set(FHDRL_TEST_EXTRA_LIBS_mapping fhdrl::io)
set(FHDRL_TEST_EXTRA_LIBS_sim fhdrl::io)
set(FHDRL_TEST_EXTRA_LIBS_planning fhdrl::io)
set(FHDRL_TEST_EXTRA_LIBS_control fhdrl::io)
set(FHDRL_TEST_EXTRA_LIBS_exploration yaml-cpp)

# Path defaults compiled into every suite (tests/test_environment.cpp); the environment overrides them.
set(FHDRL_TEST_PATHS
  FHDRL_DEFAULT_SHARED_MAPS="${PROJECT_SOURCE_DIR}/../shared/maps"
  FHDRL_DEFAULT_DATA_DIR="${PROJECT_SOURCE_DIR}/data"
  FHDRL_DEFAULT_TEST_DATA="${PROJECT_SOURCE_DIR}/tests/data"
  FHDRL_DEFAULT_BIN_DIR="${PROJECT_BINARY_DIR}")
# One GoogleTest executable per module: tests/<module>/*.cpp -> fhdrl_<module>_tests.
foreach(module core io frontier scoring mapping sim nn planning control viz exploration learning benchmark apps)
  file(GLOB test_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${module}/*.cpp)
  if(NOT test_sources)
    continue()
  endif()
  set(target fhdrl_${module}_tests)
  add_executable(${target} ${test_sources} ${CMAKE_CURRENT_SOURCE_DIR}/test_environment.cpp)
  target_compile_definitions(${target} PRIVATE ${FHDRL_TEST_PATHS})
  target_include_directories(${target} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  # Each suite links only its own module (and what that module pulls in), so one module's
  # half-written code never blocks another module's tests. Cross-module suites link the umbrella.
  if(module STREQUAL "apps")
    set(under_test fhdrl::fhdrl)
  else()
    set(under_test fhdrl::${module})
  endif()
  target_link_libraries(${target} PRIVATE ${under_test} ${FHDRL_TEST_EXTRA_LIBS_${module}}
                                          GTest::gtest GTest::gtest_main fhdrl_warnings nlohmann_json::nlohmann_json)
  gtest_discover_tests(${target} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 900)
endforeach()
# The nn suite also tests the module's private GEMM kernels (src/nn/sgemm.hpp), the planning suite
# its distance transform (src/planning/squared_distance.hpp).
foreach(suite fhdrl_nn_tests fhdrl_planning_tests)
  if(TARGET ${suite})
    target_include_directories(${suite} PRIVATE ${PROJECT_SOURCE_DIR}/src)
  endif()
endforeach()
if(TARGET fhdrl_apps_tests AND FHDRL_BUILD_APPS)
  add_dependencies(fhdrl_apps_tests ${FHDRL_APPS})  # app tests call the executables
endif()

# find_package(fhdrl) from an installed tree, exactly as a user's project would do it.
if(NOT FHDRL_SANITIZE)
  add_test(NAME consumer.find_package
    COMMAND ${CMAKE_COMMAND}
      -DFHDRL_BUILD_DIR=${PROJECT_BINARY_DIR}
      -DCONSUMER_SOURCE_DIR=${CMAKE_CURRENT_SOURCE_DIR}/consumer
      -DREADME=${PROJECT_SOURCE_DIR}/README.md
      -DMAP=${PROJECT_SOURCE_DIR}/data/maps/scenario1.yaml
      -DWORK_DIR=${PROJECT_BINARY_DIR}/consumer_test
      -P ${CMAKE_CURRENT_SOURCE_DIR}/consumer/run_consumer_test.cmake)
  set_tests_properties(consumer.find_package PROPERTIES LABELS slow TIMEOUT 600)
endif()

# Every example command of README.md and of each app's --help runs, with the arguments shown
# (tests/docs/documented_commands.py; the few long runs it shortens are listed there).
if(FHDRL_BUILD_APPS AND NOT FHDRL_SANITIZE)
  find_package(Python3 COMPONENTS Interpreter)
  if(Python3_Interpreter_FOUND)
    set(FHDRL_DOC_ARGS --source-dir ${PROJECT_SOURCE_DIR} --build-dir ${PROJECT_BINARY_DIR}
                       --shared-dir ${PROJECT_SOURCE_DIR}/../shared)
    set(FHDRL_DOC_SCRIPT ${CMAKE_CURRENT_SOURCE_DIR}/docs/documented_commands.py)
    add_test(NAME docs.readme_commands
             COMMAND ${Python3_EXECUTABLE} ${FHDRL_DOC_SCRIPT} --readme ${PROJECT_SOURCE_DIR}/README.md ${FHDRL_DOC_ARGS})
    set(FHDRL_DOC_TESTS docs.readme_commands)
    foreach(app ${FHDRL_APPS})
      add_test(NAME docs.help_examples.${app}
               COMMAND ${Python3_EXECUTABLE} ${FHDRL_DOC_SCRIPT} --help-of ${app} ${FHDRL_DOC_ARGS})
      list(APPEND FHDRL_DOC_TESTS docs.help_examples.${app})
    endforeach()
    set_tests_properties(${FHDRL_DOC_TESTS} PROPERTIES LABELS slow TIMEOUT 600)
  endif()
endif()

# The libFuzzer targets' committed corpora, replayed through their entry points in every build
# (tests/fuzz_corpus/; fuzzing itself is scripts/fuzz.sh, clang only).
set(FHDRL_FUZZ_TARGETS map_loader safetensors exploration_config training_config)
set(fuzz_sources ${CMAKE_CURRENT_SOURCE_DIR}/fuzz_corpus/fuzz_corpus_test.cpp)
foreach(name ${FHDRL_FUZZ_TARGETS})
  set(source ${PROJECT_SOURCE_DIR}/fuzz/fuzz_${name}.cpp)
  set_source_files_properties(${source} PROPERTIES COMPILE_DEFINITIONS LLVMFuzzerTestOneInput=fuzz_${name})
  list(APPEND fuzz_sources ${source})
endforeach()
add_executable(fhdrl_fuzz_corpus_tests ${fuzz_sources})
target_compile_definitions(fhdrl_fuzz_corpus_tests PRIVATE FHDRL_FUZZ_CORPUS_DIR="${PROJECT_SOURCE_DIR}/fuzz/corpus")
target_include_directories(fhdrl_fuzz_corpus_tests PRIVATE ${PROJECT_SOURCE_DIR}/fuzz)
target_link_libraries(fhdrl_fuzz_corpus_tests PRIVATE fhdrl::io fhdrl::exploration fhdrl::learning
                                                      GTest::gtest GTest::gtest_main fhdrl_warnings)
gtest_discover_tests(fhdrl_fuzz_corpus_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)
