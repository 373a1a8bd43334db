jamfarm_library(jamfarm_catalog catalog.cpp merge.cpp results_query.cpp slim.cpp snapshot.cpp sqlite.cpp writer_lock.cpp)
target_link_libraries(jamfarm_catalog PUBLIC SQLite::SQLite3 nlohmann_json::nlohmann_json)
