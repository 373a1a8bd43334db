find_package(GTest REQUIRED)
include(GoogleTest)

# One executable per concept keeps failures easy to place; all run under CTest.
function(jamfarm_test name)
  add_executable(${name} ${name}.cpp)
  target_compile_options(${name} PRIVATE ${JAMFARM_WARNINGS})
  target_link_libraries(${name} PRIVATE ${ARGN} GTest::gtest_main)
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 30)
endfunction()

jamfarm_test(test_contact_law jamfarm_engine)
jamfarm_test(test_collisions jamfarm_engine)
jamfarm_test(test_neighbors jamfarm_engine)
jamfarm_test(test_scene_io jamfarm_engine)
jamfarm_test(test_blowup jamfarm_engine)
jamfarm_test(test_preparation jamfarm_engine)
