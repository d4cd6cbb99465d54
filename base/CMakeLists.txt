# The base library: what every layer may use and nothing else (errors as values,
# text primitives, whole-file reading). It depends on no other part of vivfarm.
add_library(vivfarm_base STATIC text.cpp text_file.cpp)
target_link_libraries(vivfarm_base PUBLIC vivfarm_root PRIVATE vivfarm_warnings)
