# fhdrl_add_module(NAME [PUBLIC deps...] [PRIVATE deps...])
# One static library per module: sources are src/NAME/*.cpp, public headers include/fhdrl/NAME/.
# A module without sources yet becomes an INTERFACE library so the tree always configures.
add_library(fhdrl_warnings INTERFACE)
target_compile_options(fhdrl_warnings INTERFACE -Wall -Wextra -Wpedantic)
install(TARGETS fhdrl_warnings EXPORT fhdrlTargets)
set(FHDRL_MODULES "" CACHE INTERNAL "")

function(fhdrl_add_module name)
  cmake_parse_arguments(ARG "" "" "PUBLIC;PRIVATE" ${ARGN})
  file(GLOB sources CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/src/${name}/*.cpp)
  set(target fhdrl_${name})
  if(sources)
    add_library(${target} STATIC ${sources})
    target_include_directories(${target}
      PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
      PRIVATE ${PROJECT_SOURCE_DIR}/src)
    target_link_libraries(${target} PUBLIC ${ARG_PUBLIC} PRIVATE ${ARG_PRIVATE} $<BUILD_INTERFACE:fhdrl_warnings>)
  else()
    add_library(${target} INTERFACE)
    target_include_directories(${target}
      INTERFACE $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
    target_link_libraries(${target} INTERFACE ${ARG_PUBLIC})
  endif()
  set_target_properties(${target} PROPERTIES EXPORT_NAME ${name} OUTPUT_NAME fhdrl_${name})
  add_library(fhdrl::${name} ALIAS ${target})
  install(TARGETS ${target} EXPORT fhdrlTargets
          ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
  set(FHDRL_MODULES ${FHDRL_MODULES} ${target} CACHE INTERNAL "")
endfunction()
