# The wire protocol: one .proto schema (generated with FindProtobuf's
# protobuf_generate), the protocol constants and the frame codec.
# The generated code is its own target so that the project's warning flags
# apply to our code only. It is generated into <build>/proto/, so that it too is
# included from the one root: "proto/vivfarm.pb.h" (a SYSTEM include for the same reason).
add_library(vivfarm_proto_schema STATIC vivfarm.proto)
protobuf_generate(TARGET vivfarm_proto_schema LANGUAGE cpp
  PROTOC_OUT_DIR ${CMAKE_CURRENT_BINARY_DIR})
target_include_directories(vivfarm_proto_schema SYSTEM PUBLIC ${PROJECT_BINARY_DIR})
target_link_libraries(vivfarm_proto_schema PUBLIC protobuf::libprotobuf)

add_library(vivfarm_proto STATIC frame_codec.cpp content_hash.cpp curve_keys.cpp)
target_link_libraries(vivfarm_proto PUBLIC vivfarm_base vivfarm_proto_schema cppzmq PRIVATE vivfarm_warnings)
