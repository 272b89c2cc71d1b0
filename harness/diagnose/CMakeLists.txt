# specaa diagnose: runs a user's port of a filter beside the shipped one and names how it deviates.
# diagnose.cpp: the derivative kinds' run, contract and verdict, and the command; sweep.cpp: their
# inputs and probes; hypotheses.cpp: what each known deviation predicts and says; normal_map.cpp:
# the map kinds (normal-map, lean-map); port.cpp: reading, wrapping, bounding and timing the port;
# support.cpp: domains, tolerance, numbers; classes.cpp: the catalogue it can name (--classes).
add_library(specaa_diagnose STATIC diagnose.cpp hypotheses.cpp sweep.cpp normal_map.cpp port.cpp support.cpp classes.cpp)
target_compile_options(specaa_diagnose PRIVATE -Wall -Wextra -Wpedantic)
target_link_libraries(specaa_diagnose PUBLIC specaa_conform)
