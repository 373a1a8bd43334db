jamfarm_library(jamfarm_engine
  cell_list.cpp
  list_validity.cpp
  checkpoint.cpp
  contact_batch.cpp
  pair_scan.cpp
  engine.cpp
  gap_profile.cpp
  model.cpp
  neighbor_list.cpp
  plates.cpp
  random_plates.cpp
  grain_sizes.cpp
  preparation.cpp
  scene.cpp
  scene_io.cpp
)
target_link_libraries(jamfarm_engine PUBLIC Eigen3::Eigen PRIVATE nlohmann_json::nlohmann_json)
