# The planning service over Fast DDS: the DDS layer, master, workers, client, embedded
# cluster and the four daemons. The planning core it wraps has no DDS in it.

# deploy/profiles/gtamp.xml is built into the library (GTAMP_DDS_PROFILES overrides it).
file(READ ${PROJECT_SOURCE_DIR}/deploy/profiles/gtamp.xml GTAMP_PROFILES_XML)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/deploy/profiles/gtamp.xml)
file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/profiles_embedded.cpp.in
     "namespace gtamp::service {\nextern const char* const kEmbeddedProfiles;\nconst char* const kEmbeddedProfiles = R\"gtampxml(@GTAMP_PROFILES_XML@)gtampxml\";\n}\n")
configure_file(${CMAKE_CURRENT_BINARY_DIR}/profiles_embedded.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/profiles_embedded.cpp @ONLY)

add_library(gtamp_service STATIC
  src/dds.cpp src/codec.cpp src/worker.cpp src/job_scheduler.cpp src/master.cpp src/client.cpp src/cluster.cpp src/daemon.cpp
  src/job_store.cpp src/submission_check.cpp
  ${CMAKE_CURRENT_BINARY_DIR}/profiles_embedded.cpp)
target_include_directories(gtamp_service PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(gtamp_service PUBLIC gtamp_dds_types gtamp_master gtamp_predicates gtamp_navigation spdlog::spdlog CLI11::CLI11 Threads::Threads
                      PRIVATE SQLite::SQLite3 $<BUILD_INTERFACE:gtamp_warnings>)

foreach(role master predicates solver grounder)
  add_executable(gtamp-${role} daemons/gtamp_${role}.cpp)
  target_link_libraries(gtamp-${role} PRIVATE gtamp_service gtamp_warnings)
endforeach()
