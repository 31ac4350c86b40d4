# Numbered, runnable examples: examples/NN_name.cpp becomes the executable vigil_example_NN_name.
file(GLOB VIGIL_EXAMPLES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/[0-9][0-9]_*.cpp)
foreach(src ${VIGIL_EXAMPLES})
  get_filename_component(name ${src} NAME_WE)
  add_executable(vigil_example_${name} ${src})
  target_link_libraries(vigil_example_${name} PRIVATE vigil::vigil vigil_build_flags)
endforeach()

# Each example checks its own results and exits non-zero when a certified answer is missing.
if(VIGIL_BUILD_TESTS)
  foreach(src ${VIGIL_EXAMPLES})
    get_filename_component(name ${src} NAME_WE)
    add_test(NAME example_${name} COMMAND vigil_example_${name})
  endforeach()
endif()
