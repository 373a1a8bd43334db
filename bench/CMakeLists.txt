# Benchmarks: built with the project, run by hand (never by CTest).
add_executable(jamfarm_accuracy accuracy.cpp)
target_compile_options(jamfarm_accuracy PRIVATE ${JAMFARM_WARNINGS})
target_link_libraries(jamfarm_accuracy PRIVATE jamfarm_protocols)
add_executable(jamfarm_stopping_rules stopping_rules.cpp)
target_compile_options(jamfarm_stopping_rules PRIVATE ${JAMFARM_WARNINGS})
target_link_libraries(jamfarm_stopping_rules PRIVATE jamfarm_protocols)
