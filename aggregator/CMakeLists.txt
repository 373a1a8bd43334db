jamfarm_library(jamfarm_aggregator export.cpp flowing_fraction.cpp pressure_cusp.cpp jam_rate_divergence.cpp jam_time_shape.cpp line.cpp lines.cpp points.cpp pooled_spread.cpp power_law_fit.cpp runs.cpp watch_window.cpp)
target_link_libraries(jamfarm_aggregator PUBLIC jamfarm_catalog jamfarm_engine)
