# A user's project: the README's "Using the library" example, built against an installed fhdrl.
# run_consumer_test.cmake copies the README's CMake and C++ blocks to readme.cmake and main.cpp.
cmake_minimum_required(VERSION 3.25)
project(fhdrl_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 17)
add_executable(my_robot ${CMAKE_CURRENT_BINARY_DIR}/main.cpp)
include(${CMAKE_CURRENT_BINARY_DIR}/readme.cmake)
