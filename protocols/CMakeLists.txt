jamfarm_library(jamfarm_protocols
  block_average.cpp
  bond_order.cpp
  creep.cpp
  outcome_json.cpp
  phi_calibration.cpp
  protocol.cpp
  run_outcome.cpp
  shear_modulus.cpp
  stress_cycle.cpp
)
target_link_libraries(jamfarm_protocols PUBLIC jamfarm_engine)
target_link_libraries(jamfarm_protocols PUBLIC nlohmann_json::nlohmann_json PRIVATE OpenMP::OpenMP_CXX)
