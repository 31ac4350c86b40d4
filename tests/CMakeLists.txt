find_package(GTest REQUIRED)
include(GoogleTest)

# One test binary: every tests/{unit,property,scenario}/test_*.cpp is one unit's test file.
file(GLOB VIGIL_TEST_SOURCES CONFIGURE_DEPENDS
  ${CMAKE_CURRENT_SOURCE_DIR}/unit/test_*.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/property/test_*.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/scenario/test_*.cpp)
add_executable(vigil_tests ${VIGIL_TEST_SOURCES})
target_include_directories(vigil_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(vigil_tests PRIVATE vigil::vigil GTest::gtest_main vigil_build_flags)
gtest_discover_tests(vigil_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)

# The installed package must be usable by a consumer: install into a scratch prefix, then
# configure, build and run tests/install/consumer against it.
if(NOT VIGIL_SANITIZE)  # a sanitised static library needs sanitiser flags in every consumer
add_test(NAME install_consumer
  COMMAND ${CMAKE_COMMAND}
    -DVIGIL_BINARY_DIR=${PROJECT_BINARY_DIR}
    -DCONSUMER_SOURCE_DIR=${CMAKE_CURRENT_SOURCE_DIR}/install/consumer
    -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/install_consumer
    -DCMAKE_CXX_COMPILER=${CMAKE_CXX_COMPILER}
    -P ${CMAKE_CURRENT_SOURCE_DIR}/install/run_consumer.cmake)
set_tests_properties(install_consumer PROPERTIES TIMEOUT 600 LABELS install)
endif()
