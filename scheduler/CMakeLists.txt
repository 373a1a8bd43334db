find_path(XXHASH_INCLUDE_DIR xxhash.h REQUIRED)
find_library(XXHASH_LIBRARY xxhash REQUIRED)
jamfarm_library(jamfarm_scheduler adaptive.cpp adaptive_farm.cpp adaptive_spec.cpp campaign_spec.cpp farm.cpp shard.cpp task_runner.cpp tasks.cpp)
target_include_directories(jamfarm_scheduler PRIVATE ${XXHASH_INCLUDE_DIR})
target_link_libraries(jamfarm_scheduler PUBLIC jamfarm_catalog jamfarm_protocols jamfarm_aggregator OpenMP::OpenMP_CXX
                      PRIVATE ${XXHASH_LIBRARY})
# The MPI farm (optional: without MPI, everything else works as before).
if(JAMFARM_WITH_MPI)
  target_sources(jamfarm_scheduler PRIVATE mpi_farm.cpp)
  target_link_libraries(jamfarm_scheduler PUBLIC MPI::MPI_CXX)
  target_compile_definitions(jamfarm_scheduler PUBLIC JAMFARM_HAVE_MPI=1)
endif()
