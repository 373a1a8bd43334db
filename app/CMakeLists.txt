add_executable(jamfarm main.cpp bench_command.cpp campaign_commands.cpp run_one_command.cpp)
target_compile_options(jamfarm PRIVATE ${JAMFARM_WARNINGS})
# The version and the commit it was built from (stored in each catalog as
# code_version, e.g. "0.1.0 47bdefb1c2"; "+dirty" for uncommitted changes).
execute_process(COMMAND git -C ${PROJECT_SOURCE_DIR} describe --always --dirty=+dirty --abbrev=10
                OUTPUT_VARIABLE JAMFARM_COMMIT OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
if(NOT JAMFARM_COMMIT)
  set(JAMFARM_COMMIT "unknown commit")
endif()
target_compile_definitions(jamfarm PRIVATE JAMFARM_VERSION="${PROJECT_VERSION}" JAMFARM_COMMIT="${JAMFARM_COMMIT}")
target_link_libraries(jamfarm PRIVATE jamfarm_aggregator jamfarm_scheduler jamfarm_protocols jamfarm_engine nlohmann_json::nlohmann_json)
if(TARGET CLI11::CLI11)
  target_link_libraries(jamfarm PRIVATE CLI11::CLI11)
endif()
