fovea_add_test(sim_tests SOURCES sim_test.cpp LIBS fovea::adapters)
