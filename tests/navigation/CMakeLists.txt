gtamp_add_test(test_navigation SOURCES test_navigation.cpp LIBS gtamp_navigation ${OMPL_LIBRARIES} TIMEOUT 120)
target_include_directories(test_navigation PRIVATE ${PROJECT_SOURCE_DIR}/services/navigation/src)
