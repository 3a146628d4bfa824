find_package(benchmark REQUIRED)
file(GLOB FHDRL_BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
if(FHDRL_BENCH_SOURCES)
  add_executable(fhdrl_microbench ${FHDRL_BENCH_SOURCES})
  target_link_libraries(fhdrl_microbench PRIVATE fhdrl::fhdrl benchmark::benchmark benchmark::benchmark_main fhdrl_warnings)
  target_compile_definitions(fhdrl_microbench PRIVATE FHDRL_DATA_DIR="${PROJECT_SOURCE_DIR}/data"
                                                      FHDRL_SHARED_MAPS="${PROJECT_SOURCE_DIR}/../shared/maps")
endif()

# Fixed-work driver for callgrind instruction counts of the simulator (see its header comment).
add_executable(fhdrl_sim_profile ${CMAKE_CURRENT_SOURCE_DIR}/profile/sim_profile.cpp)
target_link_libraries(fhdrl_sim_profile PRIVATE fhdrl::fhdrl fhdrl_warnings)
target_compile_definitions(fhdrl_sim_profile PRIVATE FHDRL_SHARED_MAPS="${PROJECT_SOURCE_DIR}/../shared/maps")
