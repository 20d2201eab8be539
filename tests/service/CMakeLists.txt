gtamp_add_test(service_test SOURCES service_test.cpp LIBS gtamp_service gtamp_validator TIMEOUT 300)

# Multi-process: real daemons started by the test, each test on its own DDS domain.
gtamp_add_test(cluster_test SOURCES cluster_test.cpp LIBS gtamp_service gtamp_validator TIMEOUT 600)
target_compile_definitions(cluster_test PRIVATE
  GTAMP_BIN="$<TARGET_FILE:gtamp>"
  GTAMP_MASTER_BIN="$<TARGET_FILE:gtamp-master>"
  GTAMP_PREDICATES_BIN="$<TARGET_FILE:gtamp-predicates>"
  GTAMP_SOLVER_BIN="$<TARGET_FILE:gtamp-solver>"
  GTAMP_GROUNDER_BIN="$<TARGET_FILE:gtamp-grounder>")
add_dependencies(cluster_test gtamp gtamp-master gtamp-predicates gtamp-solver gtamp-grounder)

# The master's job scheduling on a fake clock, and the texts of the protocol's enums (no DDS).
gtamp_add_test(scheduler_test SOURCES scheduler_test.cpp LIBS gtamp_service)

# DDS-Security (profile secure-loopback): daemons with identities made by deploy/security/gtamp-certs.
gtamp_add_test(secure_test SOURCES secure_test.cpp LIBS gtamp_service TIMEOUT 600)
target_compile_definitions(secure_test PRIVATE
  GTAMP_BIN="$<TARGET_FILE:gtamp>"
  GTAMP_MASTER_BIN="$<TARGET_FILE:gtamp-master>"
  GTAMP_SERVICE_DIR="$<TARGET_FILE_DIR:gtamp-master>")
add_dependencies(secure_test gtamp gtamp-master gtamp-predicates gtamp-solver gtamp-grounder)

# A cluster that meets only through a Discovery Server, and the server killed or restarted under it.
gtamp_add_test(discovery_test SOURCES discovery_test.cpp LIBS gtamp_service TIMEOUT 600)
target_compile_definitions(discovery_test PRIVATE
  GTAMP_BIN="$<TARGET_FILE:gtamp>"
  GTAMP_MASTER_BIN="$<TARGET_FILE:gtamp-master>"
  GTAMP_PREDICATES_BIN="$<TARGET_FILE:gtamp-predicates>"
  GTAMP_SOLVER_BIN="$<TARGET_FILE:gtamp-solver>"
  GTAMP_GROUNDER_BIN="$<TARGET_FILE:gtamp-grounder>")
add_dependencies(discovery_test gtamp gtamp-master gtamp-predicates gtamp-solver gtamp-grounder)

# Three network namespaces as three hosts (needs root; skipped otherwise): lan, Discovery Server, secure.
gtamp_add_test(netns_test SOURCES netns_test.cpp LIBS gtamp_service TIMEOUT 300)
target_compile_definitions(netns_test PRIVATE
  GTAMP_BIN="$<TARGET_FILE:gtamp>"
  GTAMP_MASTER_BIN="$<TARGET_FILE:gtamp-master>"
  GTAMP_SERVICE_DIR="$<TARGET_FILE_DIR:gtamp-master>")
add_dependencies(netns_test gtamp gtamp-master gtamp-predicates gtamp-solver gtamp-grounder)

# The master's job store (SQLite, temporary files) and the number checks of submissions.
gtamp_add_test(job_store_test SOURCES job_store_test.cpp LIBS gtamp_service SQLite::SQLite3 TIMEOUT 60)
