# specaa diagnose: runs a user's port of a filter beside the shipped one and names how it deviates;
# the catalogue of deviation classes (classes.cpp) is what it can name, printed by --classes.
add_library(specaa_diagnose STATIC diagnose.cpp normal_map.cpp port.cpp support.cpp classes.cpp)
target_compile_options(specaa_diagnose PRIVATE -Wall -Wextra -Wpedantic)
target_link_libraries(specaa_diagnose PUBLIC specaa_conform)
