gtamp_add_test(timeline_test SOURCES timeline_test.cpp LIBS gtamp_grounding TIMEOUT 300)
