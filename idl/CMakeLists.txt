# Domain schema: Protobuf messages for problems, predicate tables and plans.
protobuf_generate_cpp(GTAMP_PROTO_SRCS GTAMP_PROTO_HDRS gtamp.proto)
add_library(gtamp_proto STATIC ${GTAMP_PROTO_SRCS} ${GTAMP_PROTO_HDRS})
target_include_directories(gtamp_proto SYSTEM PUBLIC ${CMAKE_CURRENT_BINARY_DIR})
target_link_libraries(gtamp_proto PUBLIC protobuf::libprotobuf)
set_target_properties(gtamp_proto PROPERTIES POSITION_INDEPENDENT_CODE ON)
