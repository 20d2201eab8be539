# Domain schema: Protobuf messages for problems, predicate tables, plans and navigation problems.
set(GTAMP_PROTO_FILES gtamp.proto)
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/navigation.proto)
  list(APPEND GTAMP_PROTO_FILES navigation.proto)
endif()
protobuf_generate_cpp(GTAMP_PROTO_SRCS GTAMP_PROTO_HDRS ${GTAMP_PROTO_FILES})
add_library(gtamp_proto STATIC ${GTAMP_PROTO_SRCS} ${GTAMP_PROTO_HDRS})
target_include_directories(gtamp_proto SYSTEM PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_BINARY_DIR}>)
target_link_libraries(gtamp_proto PUBLIC protobuf::libprotobuf)
set_target_properties(gtamp_proto PROPERTIES POSITION_INDEPENDENT_CODE ON)

# DDS envelope types, generated with fastddsgen at build time (its output changes on every
# run, so it is never committed).
find_package(fastcdr REQUIRED)
find_package(fastrtps REQUIRED)
find_program(FASTDDSGEN fastddsgen REQUIRED)
set(GTAMP_DDS_GEN_DIR ${CMAKE_CURRENT_BINARY_DIR}/dds)
set(GTAMP_DDS_GEN_FILES ${GTAMP_DDS_GEN_DIR}/gtamp_dds.cxx ${GTAMP_DDS_GEN_DIR}/gtamp_dds.h
                        ${GTAMP_DDS_GEN_DIR}/gtamp_ddsPubSubTypes.cxx ${GTAMP_DDS_GEN_DIR}/gtamp_ddsPubSubTypes.h)
add_custom_command(
  OUTPUT ${GTAMP_DDS_GEN_FILES}
  COMMAND ${CMAKE_COMMAND} -E make_directory ${GTAMP_DDS_GEN_DIR}
  COMMAND ${FASTDDSGEN} -replace -d ${GTAMP_DDS_GEN_DIR} ${CMAKE_CURRENT_SOURCE_DIR}/gtamp_dds.idl
  DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/gtamp_dds.idl
  COMMENT "fastddsgen gtamp_dds.idl")
add_library(gtamp_dds_types STATIC ${GTAMP_DDS_GEN_FILES})
target_include_directories(gtamp_dds_types SYSTEM PUBLIC $<BUILD_INTERFACE:${GTAMP_DDS_GEN_DIR}>)
target_link_libraries(gtamp_dds_types PUBLIC fastrtps fastcdr)
set_target_properties(gtamp_dds_types PROPERTIES POSITION_INDEPENDENT_CODE ON)
