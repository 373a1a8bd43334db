add_executable(jamfarm main.cpp bench_command.cpp campaign_commands.cpp export_command.cpp plan_command.cpp
                       query_command.cpp run_one_command.cpp status_command.cpp)
target_compile_options(jamfarm PRIVATE ${JAMFARM_WARNINGS})
# The version and the commit it was built from (stored in each catalog as
# code_version, e.g. "0.1.0 47bdefb1c2"; "+dirty" for uncommitted changes),
# refreshed at every build by cmake/write_commit.cmake.
set(JAMFARM_COMMIT_HEADER ${CMAKE_CURRENT_BINARY_DIR}/generated/jamfarm_commit.hpp)
add_custom_target(jamfarm_commit
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DOUTPUT=${JAMFARM_COMMIT_HEADER}
          -P ${PROJECT_SOURCE_DIR}/cmake/write_commit.cmake
  BYPRODUCTS ${JAMFARM_COMMIT_HEADER}
  COMMENT "Commit for --version")
add_dependencies(jamfarm jamfarm_commit)
target_include_directories(jamfarm PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)
target_compile_definitions(jamfarm PRIVATE JAMFARM_VERSION="${PROJECT_VERSION}")
target_link_libraries(jamfarm PRIVATE jamfarm_aggregator jamfarm_scheduler jamfarm_protocols jamfarm_engine nlohmann_json::nlohmann_json)
if(TARGET CLI11::CLI11)
  target_link_libraries(jamfarm PRIVATE CLI11::CLI11)
endif()
