find_path(XXHASH_INCLUDE_DIR xxhash.h REQUIRED)
find_library(XXHASH_LIBRARY xxhash REQUIRED)
jamfarm_library(jamfarm_scheduler campaign_spec.cpp farm.cpp spec_reader.cpp tasks.cpp)
target_include_directories(jamfarm_scheduler PRIVATE ${XXHASH_INCLUDE_DIR})
target_link_libraries(jamfarm_scheduler PUBLIC jamfarm_catalog jamfarm_protocols OpenMP::OpenMP_CXX
                      PRIVATE ${XXHASH_LIBRARY})
