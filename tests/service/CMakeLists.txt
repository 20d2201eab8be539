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

# The master's job store (SQLite, temporary files) and the number checks of submissions.
gtamp_add_test(job_store_test SOURCES job_store_test.cpp LIBS gtamp_service SQLite::SQLite3 TIMEOUT 60)
