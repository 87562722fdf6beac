# Test suite: GoogleTest binaries registered with ctest, one ctest entry per test case, each
# labelled: unit, integration, hil, slow, fuzz. Sources mirror the tree they test.
find_package(GTest REQUIRED)
include(GoogleTest)

# ep_add_test(NAME <target> SOURCES <files...> LABELS <labels...> [LIBRARIES <targets...>])
function(ep_add_test)
  cmake_parse_arguments(TEST "" "NAME" "SOURCES;LABELS;LIBRARIES" ${ARGN})
  add_executable(${TEST_NAME} ${TEST_SOURCES})
  target_link_libraries(${TEST_NAME} PRIVATE ${TEST_LIBRARIES} GTest::gtest_main ep_warnings)
  gtest_discover_tests(${TEST_NAME}
                       WORKING_DIRECTORY ${PROJECT_BINARY_DIR}
                       PROPERTIES LABELS "${TEST_LABELS}"
                       DISCOVERY_TIMEOUT 60)
endfunction()

ep_add_test(NAME shared_body_test
            SOURCES shared/body/body_network_test.cpp shared/body/equivalence_transform_test.cpp
            LABELS unit
            LIBRARIES ep::shared)

