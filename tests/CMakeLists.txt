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
jamfarm_test(test_stability jamfarm_engine)
jamfarm_test(test_preparation jamfarm_engine)
jamfarm_test(test_plates jamfarm_engine)
jamfarm_test(test_protocols jamfarm_protocols)
jamfarm_test(test_protocol_tools jamfarm_protocols OpenMP::OpenMP_CXX)

# The command line: bad arguments give a clear error and a non-zero exit.
add_executable(test_cli test_cli.cpp)
target_link_libraries(test_cli PRIVATE GTest::gtest_main nlohmann_json::nlohmann_json)
target_compile_definitions(test_cli PRIVATE JAMFARM_BIN="$<TARGET_FILE:jamfarm>")
add_dependencies(test_cli jamfarm)
gtest_discover_tests(test_cli DISCOVERY_TIMEOUT 30)

jamfarm_test(test_campaign_spec jamfarm_scheduler)
target_compile_definitions(test_campaign_spec PRIVATE JAMFARM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
jamfarm_test(test_farm jamfarm_scheduler)
target_compile_definitions(test_farm PRIVATE JAMFARM_BIN="$<TARGET_FILE:jamfarm>" JAMFARM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(test_farm jamfarm)
jamfarm_test(test_aggregator jamfarm_aggregator jamfarm_scheduler)
jamfarm_test(test_pressure_cusp jamfarm_aggregator)
jamfarm_test(test_shard jamfarm_scheduler)
jamfarm_test(test_adaptive jamfarm_scheduler)

# The MPI farm, through mpirun (only in builds with MPI).
if(JAMFARM_WITH_MPI)
  jamfarm_test(test_mpi jamfarm_scheduler)
  target_compile_definitions(test_mpi PRIVATE JAMFARM_BIN="$<TARGET_FILE:jamfarm>" MPIEXEC="${MPIEXEC_EXECUTABLE}")
  add_dependencies(test_mpi jamfarm)
endif()

# The Slurm scripts' chain with stub sbatch/scontrol/mpirun (docs/cluster.md).
add_test(NAME SlurmChain.StopSnapshotResubmitResume
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/slurm_chain.sh $<TARGET_FILE:jamfarm> ${PROJECT_SOURCE_DIR}/scripts/slurm)
set_tests_properties(SlurmChain.StopSnapshotResubmitResume PROPERTIES TIMEOUT 300)

# The committed result tables are what export makes of the committed catalogs.
add_test(NAME Results.TablesAreReproducedByExport
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/results_reproduce.sh $<TARGET_FILE:jamfarm> ${PROJECT_SOURCE_DIR}/results)
